# One static library per module folder (cmake/vkvio_modules.cmake), and vkvio::vkvio, the umbrella
# that users, apps/, python/, bench/ and the tests link. Each folder's *.cpp are its module's
# sources and its *_test.cpp its tests (one test binary per folder, vkvio_<folder>_tests). New
# files are picked up by the glob.
set(VKVIO_MODULE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
include(${PROJECT_SOURCE_DIR}/cmake/vkvio_modules.cmake)

# The layering, bottom-up: a module may include and call only itself and the modules below it
# (DEPENDS and, through them, theirs). An include that breaks this fails the build naming file:line
# (cmake/check_layering.py). docs/architecture.md says what each module does.
vkvio_add_module(core)
vkvio_add_module(camera   DEPENDS core)
vkvio_add_module(gpu      DEPENDS core VULKAN_ONLY)
vkvio_add_module(io       DEPENDS camera)
# The frontend tests read real frames through io/ (frontend/vulkan/vulkan_test_support.hpp).
vkvio_add_module(frontend DEPENDS camera gpu FOLDERS frontend frontend/cpu VULKAN_FOLDERS frontend/vulkan
                 TEST_DEPENDS io)
vkvio_add_module(backend  DEPENDS camera)
vkvio_add_module(eval     DEPENDS io)
vkvio_add_module(sim      DEPENDS io)
# The embeddable core: no files, no evaluation (the run tooling is in pipeline/).
vkvio_add_module(odometry DEPENDS frontend backend)
vkvio_add_module(pipeline DEPENDS odometry io eval)
# The MCAP export, the live viewer and its Foxglove WebSocket server (above the pipeline: it hooks into
# its callbacks and reads run directories back).
vkvio_add_module(viewer   DEPENDS pipeline)

# Third-party libraries: PUBLIC where a module's headers include them.
target_include_directories(vkvio_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(vkvio_core PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json TBB::tbb Threads::Threads)
target_compile_definitions(vkvio_core PUBLIC EIGEN_MPL2_ONLY PRIVATE VKVIO_VERSION="${PROJECT_VERSION}")
target_link_libraries(vkvio_io PRIVATE PNG::PNG yaml-cpp SQLite::SQLite3 BZip2::BZip2 JPEG::JPEG PkgConfig::LZ4 PkgConfig::ZSTD)
if(VKVIO_WITH_VULKAN)
  target_link_libraries(vkvio_gpu PUBLIC Vulkan::Vulkan)
  # Seen by every module and user: which frontends make_frontend offers, which tests run.
  target_compile_definitions(vkvio_core PUBLIC VKVIO_WITH_VULKAN=1)
endif()

get_property(VKVIO_MODULES GLOBAL PROPERTY VKVIO_MODULES)
add_library(vkvio_lib INTERFACE)
add_library(vkvio::vkvio ALIAS vkvio_lib)
set_target_properties(vkvio_lib PROPERTIES EXPORT_NAME vkvio)
# The public API (include/vkvio/*.hpp) for those who link the umbrella; modules never include it.
target_include_directories(vkvio_lib INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
foreach(module ${VKVIO_MODULES})
  target_link_libraries(vkvio_lib INTERFACE vkvio_${module})
endforeach()

# A module may register shaders or extra settings in a module.cmake beside its sources
# (vkvio_module_target names its library).
foreach(module ${VKVIO_MODULES})
  set(vkvio_module_target vkvio_${module})
  foreach(folder ${VKVIO_MODULE_${module}_FOLDERS})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${folder}/module.cmake)
      include(${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${folder}/module.cmake)
    endif()
  endforeach()
endforeach()

if(VKVIO_BUILD_TESTS)
  foreach(module ${VKVIO_MODULES})
    foreach(folder ${VKVIO_MODULE_${module}_FOLDERS})
      file(GLOB module_tests CONFIGURE_DEPENDS vkvio/${folder}/*_test.cpp)
      if(module_tests)
        string(REPLACE "/" "_" test_name "vkvio_${folder}_tests")
        add_executable(${test_name} ${module_tests})
        target_link_libraries(${test_name} PRIVATE ${VKVIO_MODULE_${module}_TEST_LINKS} vkvio_test_support GTest::gtest_main)
        vkvio_set_warnings(${test_name})
        gtest_discover_tests(${test_name} DISCOVERY_MODE PRE_TEST
          PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" ENVIRONMENT "${VKVIO_TEST_ENVIRONMENT}")
        # A module may add test-only dependencies (e.g. OpenCV as an oracle) in a tests.cmake.
        if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${folder}/tests.cmake)
          include(${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${folder}/tests.cmake)
        endif()
      endif()
    endforeach()
  endforeach()
endif()
