# The edge: island-server messages over Cyclone DDS. Types come from IDL through idlc; messages.hpp and
# cluster_messages.hpp turn them into plain C++ values, validating everything they receive. The server
# side puts a cgpip::Cluster behind DDS, so this layer links the server (which knows nothing of DDS).
idlc_generate(TARGET cgpip_idl FILES "${CMAKE_CURRENT_SOURCE_DIR}/idl/cgpip_messages.idl" WARNINGS no-implicit-extensibility)
add_library(cgpip_transport
  src/messages.cpp src/cluster_messages.cpp src/control_service.cpp src/dds_sync.cpp
  src/dds_cluster_server.cpp src/server_presence.cpp src/dds_job_source.cpp src/dds_control_client.cpp)
target_include_directories(cgpip_transport PUBLIC include)
target_link_libraries(cgpip_transport PUBLIC cgpip_server cgpip_island cgpip_datasets cgpip_idl CycloneDDS::ddsc)
