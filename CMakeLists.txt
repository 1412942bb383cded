# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.25)
project(vkvio VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VKVIO_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(VKVIO_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(VKVIO_WITH_VULKAN "Build the Vulkan frontend" ON)
option(VKVIO_WERROR "Treat warnings as errors" ON)
set(VKVIO_SANITIZE "" CACHE STRING "Sanitizers, e.g. address;undefined")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# ROS bag input: ROS 2 bags are SQLite files; ROS 1 chunks may be bz2- or lz4-compressed;
# CompressedImage messages may hold JPEG.
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(JPEG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# The live viewer's WebSocket/HTTP server (src/vkvio/viewer): websocketpp over standalone asio,
# both header-only. Required, so that `vkvio run --view` exists in every build.
find_path(VKVIO_WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp)
find_path(VKVIO_ASIO_INCLUDE_DIR asio.hpp)
if(NOT VKVIO_WEBSOCKETPP_INCLUDE_DIR OR NOT VKVIO_ASIO_INCLUDE_DIR)
  message(FATAL_ERROR "the live viewer needs websocketpp and standalone asio headers (websocketpp/server.hpp: "
                      "${VKVIO_WEBSOCKETPP_INCLUDE_DIR}, asio.hpp: ${VKVIO_ASIO_INCLUDE_DIR}); "
                      "bash scripts/setup installs them (apt-get install libwebsocketpp-dev libasio-dev)")
endif()
if(VKVIO_WITH_VULKAN)
  find_package(Vulkan REQUIRED)
  find_program(GLSLC glslc REQUIRED)
  find_program(SPIRV_VAL spirv-val REQUIRED)
endif()

# Debian's interpreter: python3-rosbag, numpy and pybind11 are installed for it (a python3 earlier
# on PATH, e.g. pyenv's, has none of them).
find_program(VKVIO_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VKVIO_PYTHON)
  find_program(VKVIO_PYTHON NAMES python3)
endif()

# The Python package (python/): on by default when Debian's pybind11 (and Python headers) are there.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${VKVIO_PYTHON})
find_package(pybind11 CONFIG QUIET)
option(VKVIO_BUILD_PYTHON "Build the vkvio Python package" ${pybind11_FOUND})
if(VKVIO_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "VKVIO_BUILD_PYTHON is ON but pybind11 was not found (apt-get install pybind11-dev python3-dev)")
endif()

include(cmake/vkvio_warnings.cmake)
include(cmake/vkvio_shaders.cmake)

if(VKVIO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_library(vkvio_test_support INTERFACE)
  target_include_directories(vkvio_test_support INTERFACE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(vkvio_test_support INTERFACE VKVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Vulkan tests run on lavapipe unless the caller pins another driver.
  set(VKVIO_LAVAPIPE_ICD "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json" CACHE FILEPATH "lavapipe ICD json")
  set(VKVIO_TEST_ENVIRONMENT "VK_DRIVER_FILES=${VKVIO_LAVAPIPE_ICD}")
endif()

add_subdirectory(src)
add_subdirectory(apps)
include(cmake/vkvio_install.cmake)
if(VKVIO_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(VKVIO_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(fuzz)  # the fuzz targets' replay over their corpus (libFuzzer: fuzz/CMakeLists.txt)
endif()
if(VKVIO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
