# The simple segmentation baselines a sceptical engineer tries first, to measure CGP-IP against.
find_package(OpenCV 4 REQUIRED COMPONENTS ml)
add_library(cgpip_baselines src/plane_threshold.cpp src/otsu_plane.cpp src/pixel_forest.cpp)
target_include_directories(cgpip_baselines PUBLIC include)
target_link_libraries(cgpip_baselines PUBLIC cgpip_island cgpip_datasets opencv_ml)
