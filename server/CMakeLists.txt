# The coordinator side: a job's best individual, verification of claims, validation and stopping, and the
# SQLite store that keeps jobs, their shards and their bests, and the cluster that runs jobs on islands.
add_library(cgpip_server src/job_coordinator.cpp src/verifier_pool.cpp src/claim_limit.cpp src/peer_limit.cpp src/job_state.cpp src/job_store.cpp src/job_settings.cpp src/job_result.cpp src/cluster.cpp src/island_share.cpp)
target_include_directories(cgpip_server PUBLIC include)
target_link_libraries(cgpip_server PUBLIC cgpip_island nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3 cgpip_image_input)
