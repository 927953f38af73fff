# Benchmarks print figures measured side by side in one run; they assert nothing about speed.
get_filename_component(CGPIP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

add_executable(bench_evaluator evaluator_bench.cpp)
target_link_libraries(bench_evaluator PRIVATE cgpip_training CLI11::CLI11)
target_compile_definitions(bench_evaluator PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")

add_executable(bench_functions functions_bench.cpp)
target_link_libraries(bench_functions PRIVATE cgpip_functions)

# Table 3.2 and section 3.4.4 (issue 6): segmentation against the simple baselines.
add_executable(bench_segmentation segmentation_table.cpp)
target_link_libraries(bench_segmentation PRIVATE cgpip_training cgpip_baselines cgpip_instances CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(bench_segmentation PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")
# Issue 12: the pixel vote of saved runs' detectors against the runs alone, re-scored without training.
add_executable(bench_vote_of_runs vote_of_runs.cpp)
target_link_libraries(bench_vote_of_runs PRIVATE cgpip_island cgpip_datasets cgpip_baselines CLI11::CLI11)
target_compile_definitions(bench_vote_of_runs PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")

add_executable(bench_export export_bench.cpp)
target_link_libraries(bench_export PRIVATE cgpip_training cgpip_codegen CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(bench_export PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")

add_executable(bench_sync sync_bench.cpp)
target_link_libraries(bench_sync PRIVATE cgpip_transport cgpip_server CLI11::CLI11)
target_compile_definitions(bench_sync PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")

# The cluster as processes of the cgpip binary, run as the cluster's tests run them (process/).
add_executable(bench_cluster cluster_bench.cpp)
target_link_libraries(bench_cluster PRIVATE cgpip_process CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(bench_cluster PRIVATE CGPIP_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(bench_cluster cgpip)

# Table 3.1 of the thesis (issue 6): noise removal against OpenCV filters; photo for fastNlMeansDenoising.
find_package(OpenCV 4 REQUIRED COMPONENTS photo)
add_executable(bench_noise noise_table.cpp)
target_link_libraries(bench_noise PRIVATE cgpip_training opencv_photo CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(bench_noise PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")

# How evaluation cost grows with images, image size and graph length.
add_executable(bench_scaling scaling_bench.cpp)
target_link_libraries(bench_scaling PRIVATE cgpip_island CLI11::CLI11)
target_compile_definitions(bench_scaling PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")

# Islands per server: 1 to 256 simulated islands against one sync server over loopback DDS.
add_executable(bench_server_capacity server_capacity_bench.cpp)
target_link_libraries(bench_server_capacity PRIVATE cgpip_transport cgpip_server CLI11::CLI11)
target_compile_definitions(bench_server_capacity PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")

# Validation MCC against wall time on the shared tasks, 1 island and all cores.
add_executable(bench_time_to_quality time_to_quality_bench.cpp)
target_link_libraries(bench_time_to_quality PRIVATE cgpip_training CLI11::CLI11)
target_compile_definitions(bench_time_to_quality PRIVATE CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}")
