# The gpu/ tests dispatch a tiny test-only kernel.
vkvio_add_shaders(TARGET ${test_name} SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_shaders/add_one.comp)
