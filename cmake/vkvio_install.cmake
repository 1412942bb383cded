# `cmake --install`: the headers, the module libraries, the vkvio app and a CMake package,
# so that another project does find_package(vkvio) and links vkvio::vkvio (docs/integration.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# vkvio::vkvio (an INTERFACE umbrella) and one static library per module, libvkvio_<module>.a.
get_property(vkvio_modules GLOBAL PROPERTY VKVIO_MODULES)
set(vkvio_module_targets)
foreach(module ${vkvio_modules})
  list(APPEND vkvio_module_targets vkvio_${module})
endforeach()
install(TARGETS vkvio_lib ${vkvio_module_targets} EXPORT vkvioTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS vkvio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# Every module header: the public ones include internal ones. Test-only headers stay out.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/vkvio DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "*_test*" EXCLUDE PATTERN "gpu_test_support.hpp" EXCLUDE PATTERN "test_shaders" EXCLUDE
        PATTERN "shaders" EXCLUDE)

set(VKVIO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vkvio)
install(EXPORT vkvioTargets NAMESPACE vkvio:: DESTINATION ${VKVIO_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vkvioConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/vkvioConfig.cmake INSTALL_DESTINATION ${VKVIO_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vkvioConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vkvioConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/vkvioConfigVersion.cmake
        DESTINATION ${VKVIO_CMAKE_DIR} COMPONENT dev)
