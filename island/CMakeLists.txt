# Evolution: fitness, the cached evaluator, the 1+4 strategy, an island and the pool of islands.
# It knows the coordinator only through coordinator.hpp, and no transport.
add_library(cgpip_island src/fitness.cpp src/evaluator.cpp src/evolution_strategy.cpp
                         src/island.cpp src/island_pool.cpp src/island_speed.cpp src/search_settings.cpp src/search_samples.cpp
                         src/pareto_front.cpp src/image_memory.cpp src/score_interval.cpp src/vote_scores.cpp)
target_include_directories(cgpip_island PUBLIC include)
target_link_libraries(cgpip_island PUBLIC cgpip_genome cgpip_datasets Threads::Threads PRIVATE cgpip_instances)
