# cgpip_json_input: reading JSON that someone else wrote (network messages, shared files, stored rows) without
# trusting it: a nesting limit enforced while parsing, and values shown in error messages without dump(),
# which recurses. It needs only nlohmann-json, so every part that reads JSON can use it.
add_library(cgpip_json_input src/bounded_json.cpp)
target_include_directories(cgpip_json_input PUBLIC include)
target_link_libraries(cgpip_json_input PUBLIC nlohmann_json::nlohmann_json)
