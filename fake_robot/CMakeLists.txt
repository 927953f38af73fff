# cgpip_fake_robot: a test double of the iCub, not product code. It stands where no robot can run: the
# name server, stereo cameras rendering a table scene through the head model, head and torso state, MoBeE's
# world and arm RPC and the LEOGrasper, all over the YARP wire protocol, plus its ground truth (localisation
# samples, datasets with exact masks). `cgpip sim` ships it so that users can try the robot side without a
# robot; the bridge never links it.
add_library(cgpip_fake_robot src/scene.cpp src/world.cpp src/simulator.cpp src/writers.cpp)
target_include_directories(cgpip_fake_robot PUBLIC include)
target_link_libraries(cgpip_fake_robot PUBLIC cgpip_yarp cgpip_localise opencv_core
                      PRIVATE cgpip_datasets opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
