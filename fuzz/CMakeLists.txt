# Fuzz targets for every parser (fuzz/targets/*.cpp, one per parser; docs/fuzzing.md).
#
# Two ways in:
#  - from the main project (add_subdirectory, tests on): vkvio_fuzz_replay_tests, a gtest binary
#    built with the project's compiler that runs every target over fuzz/corpus/<target>/ and
#    deterministic mutations of it; ctest runs it with the rest of the suite.
#  - as its own project, with clang: libFuzzer executables fuzz_<target> built with ASan + UBSan,
#    compiling only the parser sources (core, camera, io, the config loaders, eval's run files)
#    rather than the whole library:
#      cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
cmake_minimum_required(VERSION 3.25)

file(GLOB fuzz_targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/targets/*.cpp)
set(fuzz_support ${CMAKE_CURRENT_LIST_DIR}/fuzz_support.cpp ${CMAKE_CURRENT_LIST_DIR}/fixtures.cpp)

if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  add_executable(vkvio_fuzz_replay_tests ${CMAKE_CURRENT_LIST_DIR}/replay_test.cpp ${fuzz_support} ${fuzz_targets})
  target_link_libraries(vkvio_fuzz_replay_tests PRIVATE vkvio_lib GTest::gtest_main)
  target_compile_definitions(vkvio_fuzz_replay_tests PRIVATE VKVIO_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_LIST_DIR}/corpus")
  vkvio_set_warnings(vkvio_fuzz_replay_tests)
  gtest_discover_tests(vkvio_fuzz_replay_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
  return()
endif()

project(vkvio_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The libFuzzer targets need clang: cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# -O1 -g1: the sanitizers' usual level, with line numbers in reports; it compiles in a fraction
# of -O2 -g's time, which is what a CI run of a few minutes of fuzzing can afford.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Fuzz CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g1" CACHE STRING "Flags of the Fuzz build type")
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# io/ reads ROS bags too: SQLite (ROS 2), bz2 and lz4 chunks (ROS 1), zstd and lz4 chunks (MCAP), JPEG images.
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(JPEG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

set(src ${CMAKE_CURRENT_LIST_DIR}/../src)
file(GLOB parser_sources CONFIGURE_DEPENDS ${src}/vkvio/core/*.cpp ${src}/vkvio/camera/*.cpp ${src}/vkvio/io/*.cpp)
list(FILTER parser_sources EXCLUDE REGEX "_test\\.cpp$")
list(APPEND parser_sources ${src}/vkvio/backend/backend_config.cpp ${src}/vkvio/backend/backend_config_json.cpp
     ${src}/vkvio/frontend/frontend_config.cpp ${src}/vkvio/frontend/cell_grid.cpp ${src}/vkvio/eval/run_files.cpp
     ${src}/vkvio/eval/timing_stats.cpp)

# Sanitizers abort on the first report (-fno-sanitize-recover) so that libFuzzer records the input.
set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_library(vkvio_parsers STATIC ${parser_sources} ${fuzz_support})
target_include_directories(vkvio_parsers PUBLIC ${src})
target_link_libraries(vkvio_parsers PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json TBB::tbb
                      Threads::Threads PNG::PNG yaml-cpp SQLite::SQLite3 BZip2::BZip2 JPEG::JPEG PkgConfig::LZ4 PkgConfig::ZSTD)
target_compile_definitions(vkvio_parsers PUBLIC EIGEN_MPL2_ONLY PRIVATE VKVIO_VERSION="fuzz")
target_compile_options(vkvio_parsers PUBLIC ${fuzz_sanitizers} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(vkvio_parsers PUBLIC -fsanitize=address,undefined)

foreach(target_source ${fuzz_targets})
  get_filename_component(name ${target_source} NAME_WE)
  add_executable(fuzz_${name} ${target_source})
  target_link_libraries(fuzz_${name} PRIVATE vkvio_parsers)
  target_compile_definitions(fuzz_${name} PRIVATE VKVIO_FUZZ_LIBFUZZER=1)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
