# The coordinator side: a job's best individual, verification of claims, validation and stopping, and the
# SQLite store that keeps jobs, their shards and their bests.
add_library(cgpip_server src/job_coordinator.cpp src/job_store.cpp)
target_include_directories(cgpip_server PUBLIC include)
target_link_libraries(cgpip_server PUBLIC cgpip_island PRIVATE SQLite::SQLite3)
