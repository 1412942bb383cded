# The eval tests run the `vkvio` app (eval, report) and the Python tools against it.
add_dependencies(${test_name} vkvio)
target_compile_definitions(${test_name} PRIVATE VKVIO_APP_PATH="$<TARGET_FILE:vkvio>")
