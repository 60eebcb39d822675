# Installation: the engine as a CMake package (evenmesh::engine) with its headers, and the command-line tool.
#   cmake --install build --prefix PREFIX
#   # a consumer: find_package(evenmesh CONFIG REQUIRED) with CMAKE_PREFIX_PATH=PREFIX, then
#   target_link_libraries(app PRIVATE evenmesh::engine)
# Headers go to PREFIX/include/evenmesh/engine/..., so that they are included as in the source tree
# ("engine/remesh/remesh.h") without a directory named "engine" at the top of a shared include folder.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(EVENMESH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/evenmesh)
set(EVENMESH_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/evenmesh)

# The module libraries and the umbrella evenmesh::engine that links them (engine/CMakeLists.txt).
install(TARGETS evenmesh_engine ${EVENMESH_MODULE_TARGETS} EXPORT evenmeshTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine/ DESTINATION ${EVENMESH_INSTALL_INCLUDEDIR}/engine
        FILES_MATCHING PATTERN "*.h"
        # The readers' internals (they include fast_float), not part of the interface.
        PATTERN "io_internal.h" EXCLUDE
        PATTERN "text_scanner.h" EXCLUDE)
install(TARGETS evenmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT evenmeshTargets NAMESPACE evenmesh:: DESTINATION ${EVENMESH_INSTALL_CMAKEDIR})

configure_package_config_file(cmake/evenmeshConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/evenmeshConfig.cmake
                              INSTALL_DESTINATION ${EVENMESH_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/evenmeshConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/evenmeshConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/evenmeshConfigVersion.cmake
        DESTINATION ${EVENMESH_INSTALL_CMAKEDIR})
