# cgpip_deploy: `cgpip deploy` compiles an exported filter into a shared-library plugin with a small C ABI
# (plugin_abi.h), loads plugins with dlopen, and verifies them pixel for pixel against the interpreter.
# plugin_abi.h is embedded as text, so an installed cgpip writes it next to the wrapper it compiles.
set(CGPIP_PLUGIN_ABI_HEADER "${CMAKE_CURRENT_SOURCE_DIR}/include/cgpip/deploy/plugin_abi.h")
set(CGPIP_PLUGIN_ABI_TEXT_CPP "${CMAKE_CURRENT_BINARY_DIR}/plugin_abi_text.cpp")
add_custom_command(
  OUTPUT "${CGPIP_PLUGIN_ABI_TEXT_CPP}"
  COMMAND "${CMAKE_COMMAND}" -DINPUT=${CGPIP_PLUGIN_ABI_HEADER} -DOUTPUT=${CGPIP_PLUGIN_ABI_TEXT_CPP}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_plugin_abi.cmake"
  DEPENDS "${CGPIP_PLUGIN_ABI_HEADER}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_plugin_abi.cmake"
  COMMENT "Embedding plugin_abi.h for cgpip deploy"
  VERBATIM)
add_library(cgpip_deploy src/plugin.cpp src/command_line.cpp src/build_plugin.cpp
                         src/verify_plugin.cpp src/deploy_filter.cpp "${CGPIP_PLUGIN_ABI_TEXT_CPP}")
target_include_directories(cgpip_deploy PUBLIC include)
target_link_libraries(cgpip_deploy PUBLIC cgpip_codegen cgpip_genome cgpip_datasets ${CMAKE_DL_LIBS} PRIVATE cgpip_image_input)
