# Warnings are errors in our own code only; system headers (Eigen, fmt) are included with -isystem.
function(vkvio_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
  if(VKVIO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(VKVIO_SANITIZE)
    string(REPLACE ";" "," _san "${VKVIO_SANITIZE}")
    # -fno-sanitize-recover: a UBSan report aborts the test instead of scrolling past.
    target_compile_options(${target} PRIVATE -fsanitize=${_san} -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${_san})
  endif()
endfunction()
