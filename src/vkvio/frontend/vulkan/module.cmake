# The Vulkan frontend's kernels, compiled to SPIR-V at build time and embedded (cmake/vkvio_shaders.cmake).
set(vkvio_vulkan_shader_dir ${CMAKE_CURRENT_LIST_DIR}/shaders)
vkvio_add_shaders(TARGET vkvio_lib
  SOURCES
    ${vkvio_vulkan_shader_dir}/downsample_pyramid.comp
    ${vkvio_vulkan_shader_dir}/detect_fast.comp
  VARIANTS
    "track_patches_subgroup|${vkvio_vulkan_shader_dir}/track_patches.comp|-DKLT_USE_SUBGROUPS=1"
    "track_patches_shared|${vkvio_vulkan_shader_dir}/track_patches.comp|-DKLT_USE_SUBGROUPS=0"
    # FastDetectDiagnostics only: the detector dumping its tile and score map, in the shipped
    # shared-memory layout and in the original one (separate specialization-sized arrays).
    "detect_fast_debug|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1"
    "detect_fast_debug_separate|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -DDETECT_SEPARATE_SHARED_ARRAYS=1"
    "detect_fast_debug_fixed5512|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -DDETECT_FIXED_SHARED_WORDS=5512"
    # The same score written four ways (FAST_SCORE_VARIANT in detect_fast.comp) and unoptimised
    # SPIR-V: which one a driver scores correctly (the H100's driver gets variant 0 wrong).
    "detect_fast_debug_unoptimised|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -O0"
    "detect_fast_debug_score1|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -DFAST_SCORE_VARIANT=1"
    "detect_fast_debug_score2|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -DFAST_SCORE_VARIANT=2"
    "detect_fast_debug_score3|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -DFAST_SCORE_VARIANT=3"
    "detect_fast_debug_score4|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DDETECT_DEBUG_DUMP=1 -DFAST_SCORE_VARIANT=4"
    "detect_fast_score1|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DFAST_SCORE_VARIANT=1"
    "detect_fast_score2|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DFAST_SCORE_VARIANT=2"
    "detect_fast_score3|${vkvio_vulkan_shader_dir}/detect_fast.comp|-DFAST_SCORE_VARIANT=3")
