# Export of evolved programs: pruning, readable C++ for OpenCV or icVision, the Graphviz picture of a
# filter and a self-contained HTML report.

# The generated filters ship ops.hpp itself as their runtime, so generated code and the interpreter run one
# implementation. Its text is compiled into the library, so an installed `cgpip export` needs no source tree.
set(CGPIP_OPS_HEADER "${PROJECT_SOURCE_DIR}/functions/include/cgpip/functions/ops.hpp")
set(CGPIP_OPS_TEXT_CPP "${CMAKE_CURRENT_BINARY_DIR}/ops_runtime_text.cpp")
add_custom_command(
  OUTPUT "${CGPIP_OPS_TEXT_CPP}"
  COMMAND "${CMAKE_COMMAND}" -DINPUT=${CGPIP_OPS_HEADER} -DOUTPUT=${CGPIP_OPS_TEXT_CPP}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake"
  DEPENDS "${CGPIP_OPS_HEADER}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake"
  COMMENT "Embedding ops.hpp as the runtime of generated filters"
  VERBATIM)
# And the header-only labelling of instances/, for filters exported with --instances, for the same reason.
set(CGPIP_INSTANCES_HEADER "${PROJECT_SOURCE_DIR}/instances/include/cgpip/instances/instances_runtime.hpp")
set(CGPIP_INSTANCES_TEXT_CPP "${CMAKE_CURRENT_BINARY_DIR}/instances_runtime_text.cpp")
add_custom_command(
  OUTPUT "${CGPIP_INSTANCES_TEXT_CPP}"
  COMMAND "${CMAKE_COMMAND}" -DINPUT=${CGPIP_INSTANCES_HEADER} -DOUTPUT=${CGPIP_INSTANCES_TEXT_CPP}
          -DSYMBOL=kInstancesRuntimeText -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake"
  DEPENDS "${CGPIP_INSTANCES_HEADER}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake"
  COMMENT "Embedding instances_runtime.hpp as the instance labelling of generated filters"
  VERBATIM)

add_library(cgpip_codegen
  src/prune.cpp
  src/detector_scores.cpp
  src/cpp_text.cpp
  src/program_listing.cpp
  src/emit_cpp.cpp
  src/emit_icvision.cpp
  src/emit_rfmodule.cpp
  src/runtime_header.cpp
  src/base64.cpp
  src/run_process.cpp
  src/thumbnails.cpp
  src/overlay.cpp
  src/graph_svg.cpp
  src/frame_timing.cpp
  src/report_html.cpp
  src/training_images.cpp
  src/export_manifest.cpp
  src/export_detector.cpp
  src/detector_front.cpp
  "${CGPIP_OPS_TEXT_CPP}"
  "${CGPIP_INSTANCES_TEXT_CPP}")
target_include_directories(cgpip_codegen PUBLIC include PRIVATE src)
target_link_libraries(cgpip_codegen PUBLIC cgpip_island cgpip_instances)
