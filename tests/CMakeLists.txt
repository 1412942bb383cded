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
# ROS bag input (tests/bags): bags made with python3-rosbag and by writing rosbag2's SQLite/CDR
# layout, run through the app. pytest exits 5 when it collects nothing, which ctest counts as failed.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)
add_test(NAME bag_tests COMMAND ${VKVIO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/bags
         --basetemp=${CMAKE_BINARY_DIR}/test_work/bag_tests)
set_tests_properties(bag_tests PROPERTIES TIMEOUT 900
  ENVIRONMENT "VKVIO_APP=$<TARGET_FILE:vkvio>;VKVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# The installed package (cmake/vkvio_install.cmake): each installed header compiles alone, and
# examples/cpp builds against a fresh prefix and runs with every frontend of this build.
add_test(NAME install_example COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_build_example.sh
         ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${VKVIO_PYTHON} ${CMAKE_BINARY_DIR}/test_work/install_example
         $<IF:$<BOOL:${VKVIO_BUILD_PYTHON}>,ON,OFF> "cpu$<$<BOOL:${VKVIO_WITH_VULKAN}>: vulkan>")
set_tests_properties(install_example PROPERTIES TIMEOUT 600 ENVIRONMENT "${VKVIO_TEST_ENVIRONMENT}")
# The build's layering check (cmake/vkvio_modules.cmake): a planted upward include fails a build.
add_test(NAME layering_check COMMAND ${VKVIO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/layering
         --basetemp=${CMAKE_BINARY_DIR}/test_work/layering_check)
set_tests_properties(layering_check PROPERTIES TIMEOUT 300
  ENVIRONMENT "VKVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR};VKVIO_CMAKE=${CMAKE_COMMAND}")
# docs/integration.md: each of its command blocks runs as written.
add_test(NAME integration_doc COMMAND ${VKVIO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/docs
         --basetemp=${CMAKE_BINARY_DIR}/test_work/integration_doc)
set_tests_properties(integration_doc PROPERTIES TIMEOUT 600
  ENVIRONMENT "VKVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR};VKVIO_BUILD_DIR=${CMAKE_BINARY_DIR};VKVIO_PYTHON=${VKVIO_PYTHON};${VKVIO_TEST_ENVIRONMENT}")
# No source file over 500 lines (tests/file_sizes).
add_test(NAME file_sizes COMMAND ${VKVIO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/file_sizes
         --basetemp=${CMAKE_BINARY_DIR}/test_work/file_sizes)
set_tests_properties(file_sizes PROPERTIES TIMEOUT 120 ENVIRONMENT "VKVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The live viewer (tests/viewer): a Foxglove client against `vkvio run --view` and the viewer's
# faults; then the page in headless Chromium, a test of its own that ctest reports as skipped,
# naming what is missing, without chromium or web/viewer/node_modules (bash scripts/setup
# installs both).
add_test(NAME viewer_tests COMMAND ${VKVIO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/viewer
         --ignore=${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_browser.py --basetemp=${CMAKE_BINARY_DIR}/test_work/viewer_tests)
add_test(NAME viewer_browser_test COMMAND ${VKVIO_PYTHON} -m pytest -q -rs -p no:cacheprovider
         ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_browser.py --basetemp=${CMAKE_BINARY_DIR}/test_work/viewer_browser_test)
set_tests_properties(viewer_tests viewer_browser_test PROPERTIES TIMEOUT 300
  ENVIRONMENT "VKVIO_APP=$<TARGET_FILE:vkvio>;VKVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
set_tests_properties(viewer_browser_test PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
