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

# ---- The data files a user of the installed app needs (issue 24; apart from the headers above) ----
# The configs and calibrations per rig, the simulator's scenes and trajectories, and the report's
# scripts: the installed `vkvio` finds them in <prefix>/share/vkvio (core/install_paths.hpp), so
# `vkvio run --config`, `vkvio simulate` and `vkvio report` work without the source tree.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/config ${PROJECT_SOURCE_DIR}/data/calib ${PROJECT_SOURCE_DIR}/data/scenes
                  ${PROJECT_SOURCE_DIR}/data/trajectories
        DESTINATION ${CMAKE_INSTALL_DATADIR}/vkvio/data COMPONENT runtime)
# The live viewer's page, with the three.js that scripts/setup put beside it (docs/viewer.md).
# Of three.js only what the page loads (its build/ and OrbitControls) and its licence.
set(vkvio_web ${PROJECT_SOURCE_DIR}/web/viewer)
file(GLOB vkvio_web_files ${vkvio_web}/*.html ${vkvio_web}/*.js ${vkvio_web}/*.css)
install(FILES ${vkvio_web_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/vkvio/web/viewer COMPONENT runtime)
if(EXISTS ${vkvio_web}/node_modules/three/build/three.module.js)
  set(vkvio_three_to ${CMAKE_INSTALL_DATADIR}/vkvio/web/viewer/node_modules/three)
  install(FILES ${vkvio_web}/node_modules/three/build/three.module.js ${vkvio_web}/node_modules/three/build/three.core.js
          DESTINATION ${vkvio_three_to}/build COMPONENT runtime)
  install(FILES ${vkvio_web}/node_modules/three/examples/jsm/controls/OrbitControls.js
          DESTINATION ${vkvio_three_to}/examples/jsm/controls COMPONENT runtime)
  install(FILES ${vkvio_web}/node_modules/three/LICENSE DESTINATION ${vkvio_three_to} COMPONENT runtime)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/tools/plot_report.py ${PROJECT_SOURCE_DIR}/tools/eval_check.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/vkvio/tools COMPONENT runtime)
