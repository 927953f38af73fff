# The `cgpip` command. cgpip_runs holds what commands share: a whole local training run and its outputs.
add_library(cgpip_runs training_run.cpp detections.cpp)
target_include_directories(cgpip_runs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cgpip_runs PUBLIC cgpip_server cgpip_codegen)

add_executable(cgpip main.cpp train_command.cpp apply_command.cpp demo_scenes_command.cpp export_command.cpp)
target_link_libraries(cgpip PRIVATE cgpip_runs CLI11::CLI11)
