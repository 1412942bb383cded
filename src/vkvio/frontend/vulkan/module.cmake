# The Vulkan frontend's kernels, compiled to SPIR-V at build time and embedded (cmake/vkvio_shaders.cmake).
set(vkvio_vulkan_shader_dir ${CMAKE_CURRENT_LIST_DIR}/shaders)
vkvio_add_shaders(TARGET ${vkvio_module_target}
  SOURCES
    ${vkvio_vulkan_shader_dir}/downsample_pyramid.comp
    ${vkvio_vulkan_shader_dir}/fused_pyramid.comp
    ${vkvio_vulkan_shader_dir}/detect_fast.comp
    ${vkvio_vulkan_shader_dir}/keep_warm.comp
  VARIANTS
    "track_patches_subgroup|${vkvio_vulkan_shader_dir}/track_patches.comp|-DKLT_USE_SUBGROUPS=1"
    "track_patches_shared|${vkvio_vulkan_shader_dir}/track_patches.comp|-DKLT_USE_SUBGROUPS=0"
    # FastDetectDiagnostics only: the detector dumping its tile and score map, as shipped and with
    # the min/max built-ins a driver got wrong.
    "detect_fast_debug|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1"
    "detect_fast_debug_builtins|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -DFAST_SCORE_WITH_BUILTINS=1")
