# The parity binary again on lavapipe with other SIMD widths, i.e. other subgroup sizes: 4 (128-bit),
# 8 (256-bit, the default run registered by gtest_discover_tests) and 16 (512-bit). Every pass takes
# its workgroup shape from the device's subgroup size, so these runs exercise the other shapes.
# They leave out the real-KITTI cases (those run once, at the default width, when ../shared is
# there): one case skipping marks the whole run skipped, whatever its exit code, so without
# ../shared a failure at another width would have shown as a skip.
foreach(vkvio_lp_width 128 256 512)
  add_test(NAME vkvio_frontend_vulkan_tests_lp${vkvio_lp_width} COMMAND ${test_name} --gtest_filter=-*RealKitti*)
  set_tests_properties(vkvio_frontend_vulkan_tests_lp${vkvio_lp_width} PROPERTIES
    ENVIRONMENT "${VKVIO_TEST_ENVIRONMENT};LP_NATIVE_VECTOR_WIDTH=${vkvio_lp_width}"
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    LABELS "vulkan;subgroup_sizes")
endforeach()
