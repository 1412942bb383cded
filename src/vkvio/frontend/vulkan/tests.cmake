# The parity binary again on lavapipe with other SIMD widths, i.e. other subgroup sizes: 4 (128-bit),
# 8 (256-bit, the default run registered by gtest_discover_tests) and 16 (512-bit). Every pass takes
# its workgroup shape from the device's subgroup size, so these runs exercise the other shapes.
foreach(vkvio_lp_width 128 256 512)
  add_test(NAME vkvio_frontend_vulkan_tests_lp${vkvio_lp_width} COMMAND ${test_name})
  set_tests_properties(vkvio_frontend_vulkan_tests_lp${vkvio_lp_width} PROPERTIES
    ENVIRONMENT "${VKVIO_TEST_ENVIRONMENT};LP_NATIVE_VECTOR_WIDTH=${vkvio_lp_width}"
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    LABELS "vulkan;subgroup_sizes")
endforeach()
