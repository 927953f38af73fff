# The edge: island-server messages over Cyclone DDS. Types come from IDL through idlc; messages.hpp turns
# them into the transport-free structs of island/coordinator.hpp, validating everything it receives.
idlc_generate(TARGET cgpip_idl FILES "${CMAKE_CURRENT_SOURCE_DIR}/idl/cgpip_messages.idl" WARNINGS no-implicit-extensibility)
add_library(cgpip_transport src/messages.cpp src/dds_sync.cpp)
target_include_directories(cgpip_transport PUBLIC include)
target_link_libraries(cgpip_transport PUBLIC cgpip_island cgpip_idl CycloneDDS::ddsc)
