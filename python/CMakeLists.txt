# The `vkvio` Python package: the compiled core (_vkvio) beside __init__.py in
# ${CMAKE_BINARY_DIR}/python/vkvio, so `PYTHONPATH=build/python python3 -c "import vkvio"` works from
# the build tree; `cmake --install` puts the same folder under VKVIO_PYTHON_INSTALL_DIR.
set(VKVIO_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/vkvio)
file(GLOB python_binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO (slow links on 2 cores) and no stripping.
pybind11_add_module(vkvio_python MODULE NO_EXTRAS ${python_binding_sources})
set_target_properties(vkvio_python PROPERTIES OUTPUT_NAME _vkvio LIBRARY_OUTPUT_DIRECTORY ${VKVIO_PYTHON_PACKAGE_DIR})
target_link_libraries(vkvio_python PRIVATE vkvio_lib)
vkvio_set_warnings(vkvio_python)
add_custom_command(TARGET vkvio_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/__init__.py
          ${VKVIO_PYTHON_PACKAGE_DIR}/__init__.py)

set(VKVIO_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the vkvio Python package, relative to the prefix")
install(TARGETS vkvio_python LIBRARY DESTINATION ${VKVIO_PYTHON_INSTALL_DIR}/vkvio COMPONENT python)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/__init__.py DESTINATION ${VKVIO_PYTHON_INSTALL_DIR}/vkvio
        COMPONENT python)

if(VKVIO_BUILD_TESTS)
  # pytest exits 5 when it collects no test: ctest counts that as a failure, not a pass.
  # Its own --basetemp: pytest runs started side by side by ctest -j would prune each other's folders.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)
  add_test(NAME python_tests COMMAND ${VKVIO_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           --basetemp=${CMAKE_BINARY_DIR}/test_work/python_tests)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VKVIO_APP=$<TARGET_FILE:vkvio>;VKVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR};${VKVIO_TEST_ENVIRONMENT}")
endif()
