# cgpip_localise: from a blob seen by both eyes and the joint states to a 3D position. Two ways: the learned
# localiser (one MLP per axis), and the geometric head model (torso, neck, eyes, pinhole stereo) that
# triangulates and that the fake robot renders through. It knows no YARP and no image processing.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(cgpip_localise src/mlp.cpp src/localiser.cpp src/samples.cpp src/head_model.cpp)
target_include_directories(cgpip_localise PUBLIC include)
target_link_libraries(cgpip_localise PUBLIC Eigen3::Eigen cgpip_json_input PRIVATE Threads::Threads)
