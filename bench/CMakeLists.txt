find_package(benchmark QUIET)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vkvio_lib CLI11::CLI11)
  if(benchmark_FOUND)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  vkvio_set_warnings(${name})
endforeach()
# frontend_vulkan_bench's frames and its measurement, each in files of their own.
target_sources(frontend_vulkan_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/frontend_bench_frames.cpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/frontend_bench_timing.cpp)

# The backend on recorded frontend output (record once, replay without images).
add_executable(backend_replay ${CMAKE_CURRENT_SOURCE_DIR}/backend_replay.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/backend_replay_report.cpp)
target_link_libraries(backend_replay PRIVATE vkvio_lib CLI11::CLI11)
vkvio_set_warnings(backend_replay)
