cmake_minimum_required(VERSION 3.25)
project(cgpip VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Unity builds: each target's sources compile in batches of CMAKE_UNITY_BUILD_BATCH_SIZE (8), one translation
# unit a batch. Nearly every file includes OpenCV, nlohmann-json, Catch2 or CLI11, which are header-only or
# template-heavy (a file with CLI11 alone takes 11 s at -O3), so compiling them once a batch instead of once a
# file saves most of a clean build's time (README "Tests and checks" has the measurement). Files of one target
# share a unit, so their file-local names must differ. -DCMAKE_UNITY_BUILD=OFF builds file by file, which
# rebuilds one edited file faster.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()

option(CGPIP_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CGPIP_BUILD_TESTS "Build the Catch2 test suite" ON)
option(CGPIP_BUILD_BENCH "Build the benchmarks" ON)
option(CGPIP_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
if(CGPIP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)

# The layers, in dependency order: each folder only links the ones above it.
add_subdirectory(json_input)
add_subdirectory(functions)
add_subdirectory(genome)
# Instances, their matched score and their label files stand alone on OpenCV: datasets read labels16/ with them, and
# the AP50 fitness, codegen and the benchmarks score with them.
add_subdirectory(image_input)
add_subdirectory(instances)
add_subdirectory(datasets)
add_subdirectory(process)
add_subdirectory(island)
add_subdirectory(baselines)
add_subdirectory(server)
add_subdirectory(transport)
add_subdirectory(codegen)
add_subdirectory(training)
# The robot side: the YARP protocol and the localiser stand alone; deploy builds on codegen; the bridge joins
# them; the fake robot is a test double that `cgpip sim` ships.
add_subdirectory(yarp)
add_subdirectory(localise)
add_subdirectory(deploy)
add_subdirectory(robot_bridge)
add_subdirectory(fake_robot)
# The web dashboard and metrics of a server.
add_subdirectory(dashboard)
add_subdirectory(cli)
# What `cmake --install` and `cpack` ship.
add_subdirectory(packaging)
if(CGPIP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CGPIP_FUZZ)
  add_subdirectory(fuzz)
endif()
if(CGPIP_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
