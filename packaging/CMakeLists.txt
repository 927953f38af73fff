# What `cmake --install` puts on a machine, and the .deb that CPack builds from it:
#   bin/cgpip
#   include/cgpip/cgpip_ops.hpp        the runtime of exported filters (the functions' implementations)
#   include/cgpip/cgpip_instances.hpp  the instance labelling of filters exported with --instances
#   include/cgpip/plugin_abi.h         the C ABI of `cgpip deploy` plugins
#   lib/cmake/cgpip/                   find_package(cgpip): the target cgpip::runtime
#   share/bash-completion/completions/cgpip
# Robot code links an exported filter with `target_link_libraries(app cgpip::runtime)`.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS cgpip RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The DDS Security authorities and principals of a cluster (docs/cluster.md), made with openssl.
install(PROGRAMS "${PROJECT_SOURCE_DIR}/scripts/pki.sh" DESTINATION ${CMAKE_INSTALL_DATADIR}/cgpip)

# Header-only: exported filters include "cgpip_ops.hpp" (and, with --instances, "cgpip_instances.hpp"), so their
# folder is the include path.
add_library(cgpip_runtime INTERFACE)
set_target_properties(cgpip_runtime PROPERTIES EXPORT_NAME runtime)
target_include_directories(cgpip_runtime INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cgpip>)
target_link_libraries(cgpip_runtime INTERFACE opencv_core opencv_imgproc)
target_compile_features(cgpip_runtime INTERFACE cxx_std_17)
install(TARGETS cgpip_runtime EXPORT cgpipTargets)
install(FILES "${PROJECT_SOURCE_DIR}/functions/include/cgpip/functions/ops.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cgpip RENAME cgpip_ops.hpp)
install(FILES "${PROJECT_SOURCE_DIR}/instances/include/cgpip/instances/instances_runtime.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cgpip RENAME cgpip_instances.hpp)
install(FILES "${PROJECT_SOURCE_DIR}/deploy/include/cgpip/deploy/plugin_abi.h"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cgpip)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/cgpip)
install(EXPORT cgpipTargets NAMESPACE cgpip:: DESTINATION ${config_dir})
configure_package_config_file(cgpipConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/cgpipConfig.cmake"
                              INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/cgpipConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/cgpipConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/cgpipConfigVersion.cmake"
        DESTINATION ${config_dir})

# Bash completion, printed by the binary from its own option definitions at build time.
add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/cgpip.bash"
                   COMMAND cgpip completion bash > "${CMAKE_CURRENT_BINARY_DIR}/cgpip.bash"
                   DEPENDS cgpip VERBATIM)
add_custom_target(cgpip_completion ALL DEPENDS "${CMAKE_CURRENT_BINARY_DIR}/cgpip.bash")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/cgpip.bash" DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME cgpip)

# `cpack -G DEB` in the build folder: cgpip_VERSION_ARCH.deb, its dependencies found by dpkg-shlibdeps
# from the binary's shared libraries, so `apt install ./cgpip_*.deb` brings them.
set(CPACK_PACKAGE_NAME cgpip)
set(CPACK_PACKAGE_VENDOR "cgpip")
set(CPACK_PACKAGE_CONTACT "cgpip developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Cartesian Genetic Programming for Image Processing: evolve, export and deploy detectors")
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Exported filters and find_package(cgpip) need OpenCV's headers; only a compiler is the user's choice.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libopencv-dev, g++, openssl")
set(CPACK_STRIP_FILES ON)
include(CPack)
