include(Catch)

# One Catch2 main, compiled once.
add_library(cgpip_catch_main STATIC catch_main.cpp)
target_link_libraries(cgpip_catch_main PUBLIC Catch2::Catch2)

# Tests may read the real datasets and fixtures beside the repository; they never copy them.
get_filename_component(CGPIP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# Under the sanitizers (scripts/test.sh --sanitize: -O0, every access checked) a test runs several times slower;
# the learned localiser's end-to-end test trains for about 10 minutes there.
if(CGPIP_SANITIZE)
  set(CGPIP_TEST_TIMEOUT 1800)
else()
  set(CGPIP_TEST_TIMEOUT 600)
endif()

# One executable per part, from tests/<part>/*.cpp, so each part's tests build on their own. COST: the seconds a
# test of the part may take, for CTest's order (below).
function(cgpip_test_suite part)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "COST" "")
  if(NOT arg_COST)
    set(arg_COST 0)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp")
  if(NOT sources)
    return()
  endif()
  add_executable(test_${part} ${sources})
  target_link_libraries(test_${part} PRIVATE cgpip_catch_main ${arg_UNPARSED_ARGUMENTS})
  target_include_directories(test_${part} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_${part} PRIVATE
    CGPIP_SHARED_DIR="${CGPIP_SHARED_DIR}"
    CGPIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CGPIP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # A test that cannot run here (no ../shared datasets, no clang-format, ...) says "skipped: WHAT" in a
  # Catch2 WARN, and CTest then counts it as skipped rather than passed.
  catch_discover_tests(test_${part} TEST_PREFIX "${part}: " PROPERTIES TIMEOUT ${CGPIP_TEST_TIMEOUT} COST ${arg_COST}
                        SKIP_REGULAR_EXPRESSION "  skipped: ")
endfunction()

cgpip_test_suite(json_input cgpip_json_input)
cgpip_test_suite(image_input cgpip_image_input opencv_imgcodecs)
cgpip_test_suite(functions cgpip_functions)
cgpip_test_suite(genome cgpip_genome)
cgpip_test_suite(datasets cgpip_datasets)
cgpip_test_suite(island cgpip_island cgpip_datasets cgpip_instances)
cgpip_test_suite(baselines cgpip_baselines cgpip_datasets)
cgpip_test_suite(instances cgpip_instances opencv_imgproc opencv_imgcodecs)
cgpip_test_suite(server cgpip_server cgpip_datasets SQLite::SQLite3)
cgpip_test_suite(transport cgpip_transport cgpip_server)
cgpip_test_suite(training cgpip_training)
cgpip_test_suite(process cgpip_process)
cgpip_test_suite(dashboard cgpip_dashboard PkgConfig::HTTPLIB)
cgpip_test_suite(cli cgpip_datasets)

# The command-line tests run the real binary.
if(TARGET test_cli)
  # The deployment-file tests parse deploy/k8s/ as YAML.
  find_package(yaml-cpp REQUIRED)
  add_dependencies(test_cli cgpip)
  target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
endif()
cgpip_test_suite(codegen cgpip_codegen cgpip_datasets ${CMAKE_DL_LIBS})
if(TARGET test_codegen)  # the export tests compile generated code, and run `cgpip export`
  add_dependencies(test_codegen cgpip)
endif()

# CTest starts the tests of highest COST first. A clean clone has no timings of earlier runs (CTestCostData), so
# without it the long tests below, which come last, ran last and the other core waited for them. The costs are
# their seconds in a Release run here.
# The cluster's tests run real processes: a server, islands and clients of the cgpip binary (up to 50 s each).
cgpip_test_suite(cluster COST 20 cgpip_process cgpip_datasets cgpip_transport SQLite::SQLite3 nlohmann_json::nlohmann_json)
if(TARGET test_cluster)
  add_dependencies(test_cluster cgpip)
endif()
# A test that is a script of scripts/, run with bash; the script exits 77 (a CTest skip, saying why) where
# what it needs cannot run here. Arguments after the script go to it; PROPERTIES to set_tests_properties.
function(cgpip_script_test name script)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "PROPERTIES")
  add_test(NAME "${name}" COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/${script}" ${arg_UNPARSED_ARGUMENTS})
  set_tests_properties("${name}" PROPERTIES SKIP_RETURN_CODE 77 ${arg_PROPERTIES})
endfunction()
# Across hosts: network namespaces made by the script itself; it skips where they are not permitted.
cgpip_script_test("cluster: a job crosses four hosts in network namespaces" netns-cluster-test.sh
                  "$<TARGET_FILE:cgpip>" PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE COST 5)
# Two servers that could not see each other at start (a partition of namespaces) meet when it heals.
cgpip_script_test("cluster: after a healed network partition, the newer of two servers steps down" netns-partition-test.sh
                  "$<TARGET_FILE:cgpip>" PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE COST 11)
# deploy/k8s/'s Cyclone DDS configuration on a pod-like network of namespaces, with a server pod that moves.
cgpip_script_test("k8s: the manifests' DDS configuration runs without multicast, and islands recover from a moved server"
                  k8s-dds-test.sh "$<TARGET_FILE:cgpip>" PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE COST 28)
# What `cmake --install` and `cpack` ship, used as a user would: a consumer project with find_package(cgpip),
# the completion, and the .deb installed by apt on a fresh Debian 12 root (skipped without root or mirror).
cgpip_script_test("install: cmake --install gives a cgpip, a CMake package that builds an exported filter, and completion"
                  install-test.sh "${PROJECT_BINARY_DIR}" PROPERTIES TIMEOUT 600 COST 6)
cgpip_script_test("install: apt installs the cpack .deb on a fresh Debian 12, and its cgpip trains there"
                  deb-install-test.sh "${PROJECT_BINARY_DIR}" PROPERTIES TIMEOUT 900 COST 63)
# The dashboard in Debian's headless chromium against a real server, island and jobs; screenshots in the build.
cgpip_script_test("dashboard: the pages in a real browser, the JSON API, /metrics and the cancel token"
                  dashboard-test.sh "$<TARGET_FILE:cgpip>" "${PROJECT_BINARY_DIR}/dashboard-screenshots"
                  PROPERTIES TIMEOUT 600 COST 16)
# Islands under a real Slurm (munged, slurmctld, slurmd) that the script starts in a network namespace; it
# skips, saying why, where Slurm cannot start.
cgpip_script_test("slurm: islands submitted through sbatch do a job, rejoin after a requeue and leave on scancel"
                  slurm-test.sh "$<TARGET_FILE:cgpip>" PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE COST 18)
# The robot side, part by part; the YARP tests replay the captures kept in tests/data.
cgpip_test_suite(yarp cgpip_yarp)
cgpip_test_suite(localise cgpip_localise)
cgpip_test_suite(deploy cgpip_deploy)
add_dependencies(test_deploy cgpip)  # the deploy command's tests run the binary
cgpip_test_suite(fake_robot cgpip_fake_robot)
cgpip_test_suite(robot_bridge cgpip_robot_bridge cgpip_fake_robot)
add_dependencies(test_robot_bridge cgpip)  # the robot commands' tests run the binary

# The layout of the source tree: dependency direction, public headers, citations.
cgpip_test_suite(architecture)

# The benchmarks behind RESULTS.md, run on tiny budgets and checked against recomputation (not timed).
if(TARGET bench_segmentation AND TARGET bench_noise AND TARGET bench_vote_of_runs)
  cgpip_test_suite(bench cgpip_baselines cgpip_datasets nlohmann_json::nlohmann_json)
  add_dependencies(test_bench bench_segmentation bench_noise bench_vote_of_runs)
  target_include_directories(test_bench PRIVATE "${PROJECT_SOURCE_DIR}")  # bench/noise_images.hpp
endif()
