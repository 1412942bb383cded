# vkvio_add_module(<name> [FOLDERS f ...] [VULKAN_FOLDERS f ...] [VULKAN_ONLY]
#                  [DEPENDS m ...] [TEMPORARY_DEPENDS m ...] [TEST_DEPENDS m ...])
# One static library per module, vkvio_<name> (vkvio::<name>), made of the non-test *.cpp of its
# folders under ${VKVIO_MODULE_ROOT}/vkvio/ (globbed, so new files need no CMake edit), linked
# PUBLIC to the modules it DEPENDS on. Modules are declared bottom-up and may only depend on modules
# declared before them, so the table has no cycles.
#
# Every header lives under one include root and is included as "vkvio/<module>/x.hpp", so the
# include path alone cannot stop an upward include. Each module target therefore runs
# cmake/check_layering.py over its folders' files before it compiles: an include of a module that is
# neither the module itself nor below it (DEPENDS, and what they depend on) fails the build naming
# file:line. TEMPORARY_DEPENDS are allowed and linked the same way but reported at configure time:
# they mark layering the code still breaks and that is to be removed.
#
# VULKAN_ONLY modules and VULKAN_FOLDERS exist only with VKVIO_WITH_VULKAN; a dependency on a module
# left out of this build is dropped from the link, but still allowed by the include check (#if'd
# includes are scanned too, so the layering holds in every configuration).
#
# The module's test binaries link the module alone, so a test, too, cannot call into a module
# above the one it tests without saying so: TEST_DEPENDS names what its tests use besides (they sit
# above every module and may use any).
#
# Sets VKVIO_MODULE_<name>_FOLDERS (the folders built) and VKVIO_MODULE_<name>_TEST_LINKS (the
# libraries its tests link).
function(vkvio_add_module name)
  cmake_parse_arguments(ARG "VULKAN_ONLY" "" "FOLDERS;VULKAN_FOLDERS;DEPENDS;TEMPORARY_DEPENDS;TEST_DEPENDS" ${ARGN})
  if(NOT ARG_FOLDERS)
    set(ARG_FOLDERS ${name})
  endif()

  # What this module may include: itself, its dependencies and everything below them.
  set(allowed ${name})
  foreach(dep ${ARG_DEPENDS} ${ARG_TEMPORARY_DEPENDS})
    get_property(dep_declared GLOBAL PROPERTY VKVIO_MODULE_${dep}_DECLARED)
    if(NOT dep_declared)
      message(FATAL_ERROR "vkvio_add_module(${name}): '${dep}' is not declared above it; modules are "
                          "declared bottom-up (a module may depend only on lower ones)")
    endif()
    get_property(dep_allowed GLOBAL PROPERTY VKVIO_MODULE_${dep}_ALLOWED)
    list(APPEND allowed ${dep_allowed})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set_property(GLOBAL PROPERTY VKVIO_MODULE_${name}_DECLARED TRUE)
  set_property(GLOBAL PROPERTY VKVIO_MODULE_${name}_ALLOWED ${allowed})
  if(ARG_TEMPORARY_DEPENDS)
    message(STATUS "VkVIO layering: ${name} still depends on ${ARG_TEMPORARY_DEPENDS} (TEMPORARY_DEPENDS, to be removed)")
  endif()

  if(ARG_VULKAN_ONLY AND NOT VKVIO_WITH_VULKAN)
    return()
  endif()
  set(folders ${ARG_FOLDERS})
  if(VKVIO_WITH_VULKAN)
    list(APPEND folders ${ARG_VULKAN_FOLDERS})
  endif()
  set_property(GLOBAL APPEND PROPERTY VKVIO_MODULES ${name})

  set(sources)
  set(scanned)
  foreach(folder ${folders})
    file(GLOB folder_sources CONFIGURE_DEPENDS ${VKVIO_MODULE_ROOT}/vkvio/${folder}/*.cpp)
    list(FILTER folder_sources EXCLUDE REGEX "_test\\.cpp$")
    list(APPEND sources ${folder_sources})
    file(GLOB folder_headers CONFIGURE_DEPENDS ${VKVIO_MODULE_ROOT}/vkvio/${folder}/*.hpp
         ${VKVIO_MODULE_ROOT}/vkvio/${folder}/*.h)
    # Test-only headers (gpu_test_support.hpp, io_test_fixtures.hpp) belong to the test binaries,
    # which sit above every module.
    list(FILTER folder_headers EXCLUDE REGEX "_test_support\\.hpp$|_test_fixtures\\.hpp$")
    list(APPEND scanned ${folder_sources} ${folder_headers})
  endforeach()

  set(target vkvio_${name})
  # A module made only of headers (none today) still gets a library: an empty source keeps it one.
  if(NOT sources)
    set(empty ${CMAKE_CURRENT_BINARY_DIR}/vkvio_${name}_empty.cpp)
    file(WRITE ${empty} "// ${name} has no sources of its own.\n")
    list(APPEND sources ${empty})
  endif()
  add_library(${target} STATIC ${sources})
  add_library(vkvio::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME vkvio_${name} EXPORT_NAME ${name}
                                             POSITION_INDEPENDENT_CODE ON)
  foreach(dep ${ARG_DEPENDS} ${ARG_TEMPORARY_DEPENDS})
    if(TARGET vkvio_${dep})
      target_link_libraries(${target} PUBLIC vkvio_${dep})
    endif()
  endforeach()
  if(COMMAND vkvio_set_warnings)
    vkvio_set_warnings(${target})
  endif()

  if(VKVIO_LAYERING_PYTHON)
    list(REMOVE_ITEM allowed ${name})
    string(REPLACE ";" "," allowed_csv "${allowed}")
    set(stamp ${CMAKE_CURRENT_BINARY_DIR}/layering/${name}.checked)
    add_custom_command(
      OUTPUT ${stamp}
      COMMAND ${VKVIO_LAYERING_PYTHON} ${VKVIO_LAYERING_SCRIPT} --module ${name} "--allowed=${allowed_csv}" --stamp ${stamp}
              ${scanned}
      DEPENDS ${VKVIO_LAYERING_SCRIPT} ${scanned}
      COMMENT "Checking the includes of module ${name} against the layering"
      VERBATIM)
    # Listed as a source (nothing compiles it): the check runs before the module's objects build.
    target_sources(${target} PRIVATE ${stamp})
  endif()
  set(test_links ${target})
  foreach(dep ${ARG_TEST_DEPENDS})
    if(TARGET vkvio_${dep})
      list(APPEND test_links vkvio_${dep})
    endif()
  endforeach()
  set(VKVIO_MODULE_${name}_FOLDERS ${folders} PARENT_SCOPE)
  set(VKVIO_MODULE_${name}_TEST_LINKS ${test_links} PARENT_SCOPE)
endfunction()

set(VKVIO_LAYERING_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/check_layering.py)
if(NOT DEFINED VKVIO_LAYERING_PYTHON AND VKVIO_PYTHON)
  set(VKVIO_LAYERING_PYTHON ${VKVIO_PYTHON})
elseif(NOT DEFINED VKVIO_LAYERING_PYTHON)
  find_program(VKVIO_LAYERING_PYTHON NAMES python3)
  if(NOT VKVIO_LAYERING_PYTHON)
    message(WARNING "VkVIO: no python3 found, so the build does not check the module layering")
  endif()
endif()
