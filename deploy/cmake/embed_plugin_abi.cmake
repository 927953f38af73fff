# cmake -DINPUT=plugin_abi.h -DOUTPUT=file.cpp -P embed_plugin_abi.cmake
# Writes a C++ file defining cgpip::deploy::detail::kPluginAbiText, the text of INPUT byte for byte as a raw string
# literal: `cgpip deploy` writes it next to the wrapper it compiles, also from an installed binary.
file(READ "${INPUT}" text)
set(delimiter "cgpip_plugin_abi")
string(FIND "${text}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter ${delimiter}")
endif()
file(WRITE "${OUTPUT}"
  "// Generated from ${INPUT} by embed_plugin_abi.cmake; do not edit.\n"
  "namespace cgpip::deploy::detail {\n"
  "extern const char kPluginAbiText[];\n"
  "const char kPluginAbiText[] = R\"${delimiter}(${text})${delimiter}\";\n"
  "}  // namespace cgpip::deploy::detail\n")
