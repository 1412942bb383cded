# Run by `cmake --install` (component dev; cmake/vkvio_install.cmake sets VKVIO_SOURCE_DIR and
# VKVIO_INCLUDE_DESTINATION). Installs include/vkvio/*.hpp, the public API, and every module
# header of src/ that they include, directly or not: those are needed to compile against the API
# but are not part of it. Followed when installing, so a header that starts or stops being
# included needs no edit here. An include of a header that exists nowhere stops the install.
cmake_policy(SET CMP0057 NEW)  # if(IN_LIST)
set(public_dir ${VKVIO_SOURCE_DIR}/include)
set(module_dir ${VKVIO_SOURCE_DIR}/src)
file(GLOB public_headers RELATIVE ${public_dir} ${public_dir}/vkvio/*.hpp)

set(pending ${public_headers})
set(installed)
while(pending)
  list(POP_FRONT pending header)
  if(header IN_LIST installed)
    continue()
  endif()
  list(APPEND installed ${header})
  if(EXISTS ${public_dir}/${header})
    set(file ${public_dir}/${header})
  elseif(EXISTS ${module_dir}/${header})
    set(file ${module_dir}/${header})
  else()
    message(FATAL_ERROR "vkvio install: '${header}' is included by an installed header but is in "
                        "neither include/ nor src/")
  endif()
  file(STRINGS ${file} include_lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]vkvio/")
  foreach(line ${include_lines})
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<](vkvio/[^\">]+)[\">].*$" "\\1" included "${line}")
    list(APPEND pending ${included})
  endforeach()
  get_filename_component(subdir ${header} DIRECTORY)
  file(INSTALL ${file} DESTINATION ${CMAKE_INSTALL_PREFIX}/${VKVIO_INCLUDE_DESTINATION}/${subdir})
endwhile()
list(LENGTH public_headers public_count)
list(LENGTH installed installed_count)
message(STATUS "vkvio: ${public_count} public headers and the ${installed_count} headers they need in all")
