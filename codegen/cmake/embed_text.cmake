# cmake -DINPUT=file -DOUTPUT=file.cpp -DSYMBOL=kName -P embed_text.cmake
# Writes a C++ file defining cgpip::codegen::detail::SYMBOL (kOpsRuntimeText when not given), the text of INPUT
# byte for byte, as a raw string literal.
if(NOT DEFINED SYMBOL)
  set(SYMBOL kOpsRuntimeText)
endif()
file(READ "${INPUT}" text)
set(delimiter "cgpip_ops_text")
string(FIND "${text}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter ${delimiter}")
endif()
file(WRITE "${OUTPUT}"
  "// Generated from ${INPUT} by embed_text.cmake; do not edit.\n"
  "namespace cgpip::codegen::detail {\n"
  "extern const char ${SYMBOL}[];\n"
  "const char ${SYMBOL}[] = R\"${delimiter}(${text})${delimiter}\";\n"
  "}  // namespace cgpip::codegen::detail\n")
