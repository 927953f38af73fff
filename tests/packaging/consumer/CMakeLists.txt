# A robot-side project that uses an exported filter through the installed cgpip package, as a user's would:
# the filter's .hpp/.cpp from `cgpip export`, and cgpip_ops.hpp from find_package(cgpip).
cmake_minimum_required(VERSION 3.16)
project(cgpip_consumer LANGUAGES CXX)
find_package(cgpip 0.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
file(GLOB filter_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*Filter.cpp")
add_executable(detect main.cpp ${filter_sources})
target_link_libraries(detect PRIVATE cgpip::runtime opencv_imgcodecs)
# The exported class, e.g. ScenesFilter: cgpip names it after the dataset.
set(FILTER_NAME "" CACHE STRING "The class of the exported filter")
if(NOT FILTER_NAME)
  message(FATAL_ERROR "give -DFILTER_NAME=<the exported class, e.g. ScenesFilter>")
endif()
target_compile_definitions(detect PRIVATE FILTER_HEADER="${FILTER_NAME}.hpp" FILTER_CLASS=${FILTER_NAME})
