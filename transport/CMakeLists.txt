# The edge: island-server messages over Cyclone DDS. Types come from IDL through idlc; messages.hpp and
# cluster_messages.hpp turn them into plain C++ values, validating everything they receive. The server
# side puts a cgpip::Cluster behind DDS, so this layer links the server (which knows nothing of DDS).
idlc_generate(TARGET cgpip_idl FILES "${CMAKE_CURRENT_SOURCE_DIR}/idl/cgpip_messages.idl" WARNINGS no-implicit-extensibility)
add_library(cgpip_transport
  src/messages.cpp src/cluster_messages.cpp src/control_service.cpp src/dds_sync.cpp
  src/dds_cluster_server.cpp src/server_presence.cpp src/dds_job_source.cpp src/dds_control_client.cpp src/security.cpp)
target_include_directories(cgpip_transport PUBLIC include)
target_link_libraries(cgpip_transport PUBLIC cgpip_server cgpip_island cgpip_datasets cgpip_idl CycloneDDS::ddsc cgpip_image_input)

# DDS Security: Debian ships Cyclone's three plugins beside libddsc, outside the loader's path, so the
# participant QoS names them by absolute path (security.cpp). Without them, --security is refused.
find_path(CGPIP_DDS_SECURITY_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
  NO_DEFAULT_PATH)
if(CGPIP_DDS_SECURITY_DIR)
  target_compile_definitions(cgpip_transport PRIVATE CGPIP_DDS_SECURITY_DIR="${CGPIP_DDS_SECURITY_DIR}")
else()
  message(STATUS "cgpip: no DDS Security plugins found; --security will be refused")
endif()
