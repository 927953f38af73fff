# The genotype: nodes and threshold, mutation, decoding to the program it runs, and its file format.
add_library(cgpip_genome src/genome.cpp src/mutation.cpp src/phenotype.cpp src/genome_json.cpp src/interpreter.cpp
                         src/detector.cpp src/vote.cpp src/endpoint.cpp src/program_cost.cpp src/structure_key.cpp)
target_include_directories(cgpip_genome PUBLIC include)
target_link_libraries(cgpip_genome PUBLIC cgpip_functions cgpip_json_input)
