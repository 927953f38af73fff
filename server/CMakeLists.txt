# The coordinator side: a job's best individual, verification of claims, validation and stopping.
add_library(cgpip_server src/job_coordinator.cpp)
target_include_directories(cgpip_server PUBLIC include)
target_link_libraries(cgpip_server PUBLIC cgpip_island)
