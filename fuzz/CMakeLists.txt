# libFuzzer harnesses, one per way untrusted bytes come in. Built only with clang (-DCGPIP_FUZZ=ON, which
# scripts/fuzz.sh sets up in build-fuzz/ with ASan and UBSan on every library); fuzz_seeds writes the seed
# corpora from real messages and genomes, and the YARP captures in tests/data are seeds as they are.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CGPIP_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++, or run scripts/fuzz.sh")
endif()

function(cgpip_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

cgpip_fuzzer(fuzz_cluster_messages cgpip_transport)
cgpip_fuzzer(fuzz_genome cgpip_island cgpip_datasets)
cgpip_fuzzer(fuzz_yarp_decoders cgpip_yarp)
cgpip_fuzzer(fuzz_yarp_port cgpip_yarp)
cgpip_fuzzer(fuzz_yarp_names cgpip_yarp)
cgpip_fuzzer(fuzz_image_header cgpip_image_input)

add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE cgpip_transport cgpip_datasets opencv_imgcodecs)
