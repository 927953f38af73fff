# Reading image/mask folders into input planes and targets, plus the generator of the embedded demo scenes.
# Deliberately independent of the rest of cgpip: it only needs OpenCV.
add_library(cgpip_datasets
  src/planes.cpp
  src/image_io.cpp
  src/sample.cpp
  src/dataset.cpp
  src/dataset_writer.cpp
  src/split.cpp
  src/augment.cpp
  src/image_size.cpp
  src/scene_noise.cpp
  src/scene_table.cpp
  src/scene_objects.cpp
  src/scene_layout.cpp
  src/demo_scenes.cpp)
target_include_directories(cgpip_datasets PUBLIC include PRIVATE src)
target_link_libraries(cgpip_datasets PUBLIC ${OpenCV_LIBS} PRIVATE cgpip_instances cgpip_image_input)
target_include_directories(cgpip_datasets SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
