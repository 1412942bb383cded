# SPDX-License-Identifier: BSD-3-Clause
# Compiles every header of an installed VkVIO on its own, one translation unit each, against the
# installed package alone: each must include what it uses, and nothing it includes may be missing
# from the prefix (tests/install/install_and_build_example.sh).
#   cmake -S tests/install/each_header -B BUILD -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.25)
project(vkvio_each_header LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
find_package(vkvio 0.1 REQUIRED)
get_target_property(vkvio_include_dirs vkvio::core INTERFACE_INCLUDE_DIRECTORIES)
list(GET vkvio_include_dirs 0 vkvio_include_dir)
file(GLOB_RECURSE headers RELATIVE ${vkvio_include_dir} ${vkvio_include_dir}/vkvio/*.hpp ${vkvio_include_dir}/vkvio/*.h)
if(NOT headers)
  message(FATAL_ERROR "no headers under ${vkvio_include_dir}/vkvio")
endif()
set(units)
foreach(header ${headers})
  string(MAKE_C_IDENTIFIER ${header} unit)
  set(unit ${CMAKE_CURRENT_BINARY_DIR}/units/${unit}.cpp)
  # Included twice: the include guard (#pragma once) is checked as well.
  file(CONFIGURE OUTPUT ${unit} CONTENT "#include \"${header}\"\n#include \"${header}\"\n")
  list(APPEND units ${unit})
endforeach()
list(LENGTH headers header_count)
message(STATUS "compiling ${header_count} installed headers, each on its own")
add_library(each_header OBJECT ${units})
target_link_libraries(each_header PRIVATE vkvio::vkvio)
target_compile_options(each_header PRIVATE -Wall -Wextra -Werror)
