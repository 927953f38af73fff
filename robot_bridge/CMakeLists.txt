# The robot side of cgpip. cgpip_yarp speaks the YARP wire protocol natively (YARP is not packaged in
# Debian): Bottles, image headers, framing, the name server, port connections, and a name-server peer
# for tests and `cgpip sim`. It needs only OpenCV core (for cv::Mat images) and threads.
add_library(cgpip_yarp
  src/yarp/bytes.cpp src/yarp/bottle.cpp src/yarp/image_header.cpp src/yarp/wire.cpp src/yarp/socket.cpp
  src/yarp/name_client.cpp src/yarp/name_server.cpp src/yarp/port.cpp)
target_include_directories(cgpip_yarp PUBLIC include)
target_link_libraries(cgpip_yarp PUBLIC opencv_core Threads::Threads)

# The learned 3D localiser of thesis section 3.5 (one MLP per axis), its sample files and model files.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(cgpip_localise src/localise/mlp.cpp src/localise/localiser.cpp src/localise/samples.cpp)
target_include_directories(cgpip_localise PUBLIC include)
target_link_libraries(cgpip_localise PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE Threads::Threads)

# cgpip_head_model: the simplified iCub head (torso, neck, eyes, pinhole stereo) that `cgpip sim` renders
# through and the geometric localiser triangulates with; its calibration file is JSON.
add_library(cgpip_head_model src/head_model.cpp)
target_include_directories(cgpip_head_model PUBLIC include)
target_link_libraries(cgpip_head_model PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)

# cgpip_sim: the simulated robot of `cgpip sim` (name server, stereo cameras rendering a table scene, head and
# torso state, MoBeE world and arm RPC, LEOGrasper), plus its ground-truth writers (samples, datasets).
add_library(cgpip_sim src/sim/scene.cpp src/sim/world.cpp src/sim/simulator.cpp src/sim/writers.cpp)
target_include_directories(cgpip_sim PUBLIC include)
target_link_libraries(cgpip_sim PUBLIC cgpip_yarp cgpip_head_model opencv_core
                      PRIVATE opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)

# cgpip_deploy: `cgpip deploy` compiles an exported filter into a shared-library plugin with a small C ABI
# (deploy/plugin_abi.h), loads plugins with dlopen, and verifies them pixel for pixel against the interpreter.
# plugin_abi.h is embedded as text, so an installed cgpip writes it next to the wrapper it compiles.
set(CGPIP_PLUGIN_ABI_HEADER "${CMAKE_CURRENT_SOURCE_DIR}/include/cgpip/robot_bridge/deploy/plugin_abi.h")
set(CGPIP_PLUGIN_ABI_TEXT_CPP "${CMAKE_CURRENT_BINARY_DIR}/plugin_abi_text.cpp")
add_custom_command(
  OUTPUT "${CGPIP_PLUGIN_ABI_TEXT_CPP}"
  COMMAND "${CMAKE_COMMAND}" -DINPUT=${CGPIP_PLUGIN_ABI_HEADER} -DOUTPUT=${CGPIP_PLUGIN_ABI_TEXT_CPP}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_plugin_abi.cmake"
  DEPENDS "${CGPIP_PLUGIN_ABI_HEADER}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_plugin_abi.cmake"
  COMMENT "Embedding plugin_abi.h for cgpip deploy"
  VERBATIM)
add_library(cgpip_deploy src/deploy/plugin.cpp src/deploy/command_line.cpp src/deploy/build_plugin.cpp
                         src/deploy/verify_plugin.cpp src/deploy/deploy_filter.cpp "${CGPIP_PLUGIN_ABI_TEXT_CPP}")
target_include_directories(cgpip_deploy PUBLIC include)
target_link_libraries(cgpip_deploy PUBLIC cgpip_codegen cgpip_genome cgpip_datasets ${CMAKE_DL_LIBS})

# cgpip_bridge: `cgpip bridge` (issue 5 section 3): deployed filters on the robot's cameras, blobs published in
# icVision's form, learned or geometric localisation, MoBeE's world model and the grasp reflex.
add_library(cgpip_bridge src/bridge/blobs.cpp src/bridge/stereo_pairing.cpp src/bridge/rpc.cpp
                         src/bridge/world_model.cpp src/bridge/grasp.cpp src/bridge/localisation.cpp
                         src/bridge/recorder.cpp src/bridge/bridge.cpp)
target_include_directories(cgpip_bridge PUBLIC include)
target_link_libraries(cgpip_bridge PUBLIC cgpip_yarp cgpip_deploy cgpip_localise cgpip_head_model
                      PRIVATE opencv_imgproc opencv_imgcodecs)
