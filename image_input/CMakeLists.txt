# cgpip_image_input: reading image files that someone else made (datasets people share, images to apply a detector
# to, shards from the network) without trusting them: the size in the header is checked before anything is decoded,
# so that a small file cannot unpack into gigabytes. It needs only OpenCV's codecs, so every part that reads an
# image file can use it.
add_library(cgpip_image_input src/image_header.cpp src/read_image.cpp)
target_include_directories(cgpip_image_input PUBLIC include)
target_link_libraries(cgpip_image_input PUBLIC opencv_core opencv_imgcodecs)
