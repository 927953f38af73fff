# The robot side of cgpip. cgpip_yarp speaks the YARP wire protocol natively (YARP is not packaged in
# Debian): Bottles, image headers, framing, the name server, port connections, and a name-server peer
# for tests and `cgpip sim`. It needs only OpenCV core (for cv::Mat images) and threads.
add_library(cgpip_yarp
  src/yarp/bytes.cpp src/yarp/bottle.cpp src/yarp/image_header.cpp src/yarp/wire.cpp src/yarp/socket.cpp
  src/yarp/name_client.cpp src/yarp/name_server.cpp src/yarp/port.cpp)
target_include_directories(cgpip_yarp PUBLIC include)
target_link_libraries(cgpip_yarp PUBLIC opencv_core Threads::Threads)
