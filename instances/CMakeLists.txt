# cgpip_instances: from a mask to object instances (connected components or a marker-controlled watershed), the
# matched-instances score (AP at IoU 0.5) and the instance label files. It needs only OpenCV, so an endpoint, a
# fitness or a benchmark can use it without pulling in the rest. The labelling is header-only
# (instances_runtime.hpp, which exported filters carry), so imgproc is part of the public interface.
add_library(cgpip_instances src/label_instances.cpp src/match_instances.cpp src/instance_labels_file.cpp)
target_include_directories(cgpip_instances PUBLIC include)
target_link_libraries(cgpip_instances PUBLIC opencv_core opencv_imgproc PRIVATE opencv_imgcodecs cgpip_image_input)
