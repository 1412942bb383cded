# One library, vkvio::vkvio, made of the module folders (the data flow: core → camera → io →
# frontend → backend → odometry → eval → pipeline → viewer). Each folder's *.cpp are its sources and its *_test.cpp its
# tests (one test binary per module, vkvio_<module>_tests). New files are picked up by the glob.
set(VKVIO_MODULES core camera io frontend frontend/cpu backend odometry eval pipeline viewer sim)
if(VKVIO_WITH_VULKAN)
  list(APPEND VKVIO_MODULES gpu frontend/vulkan)
endif()

add_library(vkvio_lib STATIC)
add_library(vkvio::vkvio ALIAS vkvio_lib)
set_target_properties(vkvio_lib PROPERTIES OUTPUT_NAME vkvio POSITION_INDEPENDENT_CODE ON EXPORT_NAME vkvio)
target_include_directories(vkvio_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(vkvio_lib
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
  PRIVATE PNG::PNG yaml-cpp SQLite::SQLite3 BZip2::BZip2 JPEG::JPEG PkgConfig::LZ4 PkgConfig::ZSTD)
target_compile_definitions(vkvio_lib PUBLIC EIGEN_MPL2_ONLY PRIVATE VKVIO_VERSION="${PROJECT_VERSION}")
if(VKVIO_WITH_VULKAN)
  target_link_libraries(vkvio_lib PUBLIC Vulkan::Vulkan)
  target_compile_definitions(vkvio_lib PUBLIC VKVIO_WITH_VULKAN=1)
endif()
vkvio_set_warnings(vkvio_lib)

foreach(module ${VKVIO_MODULES})
  file(GLOB module_sources CONFIGURE_DEPENDS vkvio/${module}/*.cpp)
  list(FILTER module_sources EXCLUDE REGEX "_test\\.cpp$")
  target_sources(vkvio_lib PRIVATE ${module_sources})
  # A module may register shaders or extra settings in a module.cmake beside its sources.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${module}/module.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${module}/module.cmake)
  endif()
endforeach()

if(VKVIO_BUILD_TESTS)
  foreach(module ${VKVIO_MODULES})
    file(GLOB module_tests CONFIGURE_DEPENDS vkvio/${module}/*_test.cpp)
    if(module_tests)
      string(REPLACE "/" "_" test_name "vkvio_${module}_tests")
      add_executable(${test_name} ${module_tests})
      target_link_libraries(${test_name} PRIVATE vkvio_lib vkvio_test_support GTest::gtest_main)
      vkvio_set_warnings(${test_name})
      gtest_discover_tests(${test_name} DISCOVERY_MODE PRE_TEST
        PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" ENVIRONMENT "${VKVIO_TEST_ENVIRONMENT}")
      # A module may add test-only dependencies (e.g. OpenCV as an oracle) in a tests.cmake.
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${module}/tests.cmake)
        include(${CMAKE_CURRENT_SOURCE_DIR}/vkvio/${module}/tests.cmake)
      endif()
    endif()
  endforeach()
endif()
