file(GLOB app_sources CONFIGURE_DEPENDS vkvio/*.cpp)
add_executable(vkvio ${app_sources})
target_link_libraries(vkvio PRIVATE vkvio_lib CLI11::CLI11)
vkvio_set_warnings(vkvio)
