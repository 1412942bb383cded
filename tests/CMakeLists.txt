# Cross-module tests only (end-to-end, bad inputs, parity); module tests sit beside their code.
file(GLOB_RECURSE integration_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(integration_tests)
  add_executable(vkvio_integration_tests ${integration_tests})
  target_link_libraries(vkvio_integration_tests PRIVATE vkvio_lib vkvio_test_support GTest::gtest_main)
  vkvio_set_warnings(vkvio_integration_tests)
  # End-to-end and rig tests run the app on sequences rendered by the app itself (`vkvio simulate`,
  # through tests/support/simulate_cached.sh, cached in the build tree).
  add_dependencies(vkvio_integration_tests vkvio)
  target_compile_definitions(vkvio_integration_tests PRIVATE VKVIO_APP_PATH="$<TARGET_FILE:vkvio>"
    VKVIO_TEST_WORK_DIR="${CMAKE_BINARY_DIR}/test_work")
  gtest_discover_tests(vkvio_integration_tests DISCOVERY_MODE PRE_TEST
    PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" ENVIRONMENT "${VKVIO_TEST_ENVIRONMENT}")
endif()
