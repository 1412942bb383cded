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
# The pure-Python part (wrappers, vkvio.batch, the .pyi stubs and py.typed) beside the compiled core.
file(GLOB vkvio_python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/py.typed)
# A target of its own, run on every build: an edited .py is copied even when _vkvio is up to date.
add_custom_target(vkvio_python_sources ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${VKVIO_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${vkvio_python_files} ${VKVIO_PYTHON_PACKAGE_DIR}/)
add_dependencies(vkvio_python vkvio_python_sources)

set(VKVIO_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the vkvio Python package, relative to the prefix")
install(TARGETS vkvio_python LIBRARY DESTINATION ${VKVIO_PYTHON_INSTALL_DIR}/vkvio COMPONENT python)
install(FILES ${vkvio_python_files} DESTINATION ${VKVIO_PYTHON_INSTALL_DIR}/vkvio
        COMPONENT python)

if(VKVIO_BUILD_TESTS)
  # pytest exits 5 when it collects no test: ctest counts that as a failure, not a pass.
  # Its own --basetemp: pytest runs started side by side by ctest -j would prune each other's folders.
  # Three ctest entries, so that ctest -j runs them side by side: the API, Dask batch and pip install.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)
  set(vkvio_python_test_env
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VKVIO_APP=$<TARGET_FILE:vkvio>;VKVIO_BUILD_DIR=${CMAKE_BINARY_DIR};VKVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR};${VKVIO_TEST_ENVIRONMENT}")
  foreach(suite IN ITEMS python_tests:test_vkvio.py+test_api.py python_batch_tests:test_batch.py
                         python_packaging_tests:test_packaging.py)
    string(REPLACE ":" ";" parts ${suite})
    list(GET parts 0 test_name)
    list(GET parts 1 files)
    string(REPLACE "+" ";" files ${files})
    list(TRANSFORM files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/tests/)
    add_test(NAME ${test_name} COMMAND ${VKVIO_PYTHON} -m pytest -q -p no:cacheprovider ${files}
             --basetemp=${CMAKE_BINARY_DIR}/test_work/${test_name})
    set_tests_properties(${test_name} PROPERTIES TIMEOUT 600 ENVIRONMENT "${vkvio_python_test_env}")
  endforeach()
endif()
