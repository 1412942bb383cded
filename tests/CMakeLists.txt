# Cross-module tests only (end-to-end, bad inputs, parity); module tests sit beside their code.
file(GLOB_RECURSE integration_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(integration_tests)
  add_executable(vkvio_integration_tests ${integration_tests})
  target_link_libraries(vkvio_integration_tests PRIVATE vkvio_lib vkvio_test_support GTest::gtest_main)
  vkvio_set_warnings(vkvio_integration_tests)
  gtest_discover_tests(vkvio_integration_tests DISCOVERY_MODE PRE_TEST
    PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" ENVIRONMENT "${VKVIO_TEST_ENVIRONMENT}")
endif()
