# cgpip_robot_bridge: `cgpip bridge`. Deployed filters on the robot's cameras, blobs published in icVision's
# form, learned or geometric localisation, MoBeE's world model and the grasp reflex.
add_library(cgpip_robot_bridge src/blobs.cpp src/stereo_pairing.cpp src/rpc.cpp
                               src/world_model.cpp src/grasp.cpp src/localisation.cpp
                               src/recorder.cpp src/bridge.cpp)
target_include_directories(cgpip_robot_bridge PUBLIC include)
target_link_libraries(cgpip_robot_bridge PUBLIC cgpip_yarp cgpip_deploy cgpip_localise
                      PRIVATE opencv_imgproc opencv_imgcodecs)
