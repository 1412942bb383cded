# `cmake --install`: the public headers, the module libraries, the vkvio app and a CMake package,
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
# The public headers (include/vkvio/*.hpp, docs/integration.md) and the module headers they
# include, found when installing by following their includes (cmake/vkvio_install_headers.cmake):
# nothing else of src/ is installed, so no test-only or Vulkan-internal header can leak out.
install(CODE "set(VKVIO_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
set(VKVIO_INCLUDE_DESTINATION \"${CMAKE_INSTALL_INCLUDEDIR}\")" COMPONENT dev)
install(SCRIPT ${PROJECT_SOURCE_DIR}/cmake/vkvio_install_headers.cmake COMPONENT dev)

set(VKVIO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vkvio)
install(EXPORT vkvioTargets NAMESPACE vkvio:: DESTINATION ${VKVIO_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vkvioConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/vkvioConfig.cmake INSTALL_DESTINATION ${VKVIO_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vkvioConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vkvioConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/vkvioConfigVersion.cmake
        DESTINATION ${VKVIO_CMAKE_DIR} COMPONENT dev)
