# The web dashboard and the Prometheus metrics of a server: pages, JSON and pictures over HTTP
# (cpp-httplib, Debian's libcpp-httplib-dev), read from the cluster and its job results.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(LibArchive REQUIRED)  # the export as one download
add_library(cgpip_dashboard STATIC src/dashboard.cpp src/pages.cpp src/curves.cpp src/metrics.cpp src/archive.cpp)
target_include_directories(cgpip_dashboard PUBLIC include PRIVATE src)
target_link_libraries(cgpip_dashboard PUBLIC cgpip_training cgpip_transport PRIVATE PkgConfig::HTTPLIB LibArchive::LibArchive)
