# Where the Python tools live and which interpreter runs them, baked into python_tool.cpp only
# (so changing them recompiles one file). Both can be overridden at run time: VKVIO_TOOLS_DIR,
# VKVIO_PYTHON.
if(NOT VKVIO_PYTHON3)
  find_program(VKVIO_PATH_PYTHON3 python3)
  foreach(candidate ${VKVIO_PATH_PYTHON3} /usr/bin/python3)
    if(candidate AND EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import numpy, matplotlib"
                      RESULT_VARIABLE vkvio_python_rc OUTPUT_QUIET ERROR_QUIET)
      if(vkvio_python_rc EQUAL 0)
        set(VKVIO_PYTHON3 ${candidate} CACHE FILEPATH "python3 with numpy and matplotlib for tools/")
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT VKVIO_PYTHON3)
  message(STATUS "VkVIO: no python3 with numpy and matplotlib found; vkvio report will need VKVIO_PYTHON")
  set(vkvio_python_define "python3")
else()
  message(STATUS "VkVIO: tools/ run with ${VKVIO_PYTHON3}")
  set(vkvio_python_define "${VKVIO_PYTHON3}")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/vkvio/eval/python_tool.cpp PROPERTIES COMPILE_DEFINITIONS
  "VKVIO_REPO_TOOLS_DIR=\"${PROJECT_SOURCE_DIR}/tools\";VKVIO_PYTHON3=\"${vkvio_python_define}\"")
