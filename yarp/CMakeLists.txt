# cgpip_yarp: the YARP wire protocol, spoken natively because YARP is not packaged in Debian. Bottles, image
# headers, carriers and framing, the name server (client and a peer for tests and the fake robot), and ports
# that accept `yarp connect`. Like YARP's own libYARP_os it knows nothing of what travels over it, so it needs
# only OpenCV core (for cv::Mat images) and threads.
add_library(cgpip_yarp
  src/bytes.cpp src/bottle.cpp src/image_header.cpp src/wire.cpp src/socket.cpp
  src/name_client.cpp src/name_server.cpp src/port.cpp)
target_include_directories(cgpip_yarp PUBLIC include)
target_link_libraries(cgpip_yarp PUBLIC opencv_core Threads::Threads)
