# SPDX-License-Identifier: BSD-3-Clause
# A program built against an installed VkVIO:
#   cmake -S examples/cpp -B build_example -DCMAKE_PREFIX_PATH=/where/vkvio/is/installed
cmake_minimum_required(VERSION 3.25)
project(vkvio_live_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(vkvio 0.1 REQUIRED)
add_executable(live_odometry live_odometry.cpp)
target_link_libraries(live_odometry PRIVATE vkvio::vkvio)
