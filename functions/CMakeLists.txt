# The image functions of appendix A. ops.hpp is header-only on purpose: the exporter copies it next to
# generated filters, so generated code and the interpreter run the very same implementation.
add_library(cgpip_functions src/function_set.cpp src/function_costs.cpp)
target_include_directories(cgpip_functions PUBLIC include)
target_link_libraries(cgpip_functions PUBLIC ${OpenCV_LIBS})
target_include_directories(cgpip_functions SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
