# The `cgpip` command.
add_executable(cgpip main.cpp train_command.cpp apply_command.cpp demo_scenes_command.cpp export_command.cpp
                     server_command.cpp island_command.cpp submit_command.cpp job_state_commands.cpp
                     results_command.cpp job_options.cpp dds_options.cpp event_log.cpp stop_signal.cpp
                     deploy_command.cpp localise_command.cpp sim_command.cpp bridge_command.cpp help_commands.cpp
                     http_options.cpp yarp_options.cpp)
target_link_libraries(cgpip PRIVATE cgpip_image_input cgpip_dashboard cgpip_training cgpip_instances cgpip_transport cgpip_deploy cgpip_localise cgpip_fake_robot cgpip_robot_bridge
                      CLI11::CLI11)
