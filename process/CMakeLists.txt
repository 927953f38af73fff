# Child processes of the cgpip binary, run side by side: started with their output in files, signalled,
# waited for with a timeout, never left behind. Stands alone; tests/cluster and bench_cluster use it.
add_library(cgpip_process src/child_process.cpp)
target_include_directories(cgpip_process PUBLIC include)
