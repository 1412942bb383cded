// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan frontend's speed switches and its in-place input formats (vulkan_frontend.hpp).
#pragma once

#include <cstdint>

namespace vkvio::frontend::vulkan {

/// The keep-warm's dispatches (keep_warm.hpp; on with FrontendConfig::vulkan_keep_warm).
struct KeepWarmOptions {
  double interval_ms = 2.0;    ///< idle time before each keep-warm dispatch
  uint32_t workgroups = 64;    ///< of 64 invocations each
  uint32_t iterations = 2048;  ///< dependent integer multiply-adds per invocation (a few µs at working clock)
};

/// How the pyramid's levels are dispatched (VulkanTuning::pyramid, PyramidPass). The fused ways fall
/// back to the levels where the layout or the device's shared memory does not allow them.
enum class PyramidMode {
  Levels,           ///< one dispatch and one barrier per level
  Fused,            ///< ONE dispatch for every level (fused_pyramid.comp; level 0 read with halos)
  Level1ThenFused,  ///< the level-1 dispatch (small halos of level 0), then one for all of levels 2..
};

/// Speed switches of the Vulkan frontend, none of which changes a result: all on by default; the
/// benchmark turns each off (--no-…) so that one run measures what each contributes.
struct VulkanTuning {
  /// Poll the frame's fence this long before blocking on it (0 = block at once): a blocking wait
  /// pays the driver's wake-up latency, most of a short frame's time and spread.
  double spin_wait_ms = 2.0;
  /// One dispatch per pyramid level, one for every camera's temporal tracking, one for the matching
  /// into every other camera and one for the non-overlap detection of cameras ≥ 1 (of one size);
  /// else one dispatch per camera each.
  bool batch_cameras = true;
  /// The level-1 pyramid dispatch reads level 0 straight from the host-written upload buffer and
  /// writes it into the atlas (and copies the occupancy seeds): no upload copy and no barrier for it.
  bool level0_from_upload = true;
  /// ... for 16-bit level-0 pixels too. Off by default: a DMA copy of 16-bit images plus its barrier
  /// beat the level-1 dispatch reading them across PCIe at 2×1440×1080 in every run (H100 0.98 vs
  /// 1.16 ms, H200 0.68 vs 0.81 ms per frame with copied input), and was within run-to-run noise
  /// (±0.02 ms) at EuRoC size. 8-bit pixels are still read there (half the bytes, widened on the
  /// GPU): the copy path would have to widen them on the host first.
  bool level0_from_upload_16bit = false;
  /// process() writes images of 8-bit content (every low byte 0, as decoded from 8-bit PNGs) into
  /// upload memory as 8-bit pixels, found in the same pass that copies them: half the bytes to write
  /// and for the GPU to read, as in-place 8-bit input. At the first frame with 16-bit content it
  /// copies that frame as it is and stops trying (with level0_from_upload only).
  bool narrow_8bit_input = true;
  /// Record each frame kind's command buffer once (per atlas parity, first frame or not) and reuse
  /// it: the tracking dispatches read their workgroup counts from a host-written indirect buffer.
  /// (Frames with reprojection matching guesses are split in two submits and recorded anew.)
  bool prerecord = true;
  /// Results are written straight into the host-cached readback memory, with no copy command (and
  /// no barrier for one) at the end of the frame: tracks, matches and the other cameras' detection
  /// slots by the passes that make them (no later pass reads them), cam0's slots by the matching
  /// pass that reads them anyway.
  bool results_to_host = true;
  /// GPU timestamps between the stages (GpuStageTimes); off, the frame has no timestamp writes
  /// and every GPU stage time reads 0.
  bool gpu_timestamps = true;
  /// When the calibration gives every camera's resolution: allocate everything, record every frame
  /// kind's command buffer and run the first frame kinds once on blank images (results discarded)
  /// at construction, so that the first frame pays no pipeline, recording or memory first use (on
  /// the six-rig table it cost up to 60 ms). Off: all of that happens in the first frame.
  bool prepare_at_construction = true;
  /// The other cameras' non-overlap detection in the same step as cam0's (no barrier between the
  /// two dispatches), before the matching instead of after it: one dependent step fewer per
  /// frame. The cells that the matches then occupy lose their detections on the host, which is
  /// what the CPU frontend's detection after the matching skips. (Frames split for reprojection
  /// guesses keep the order.)
  bool detect_before_matching = true;
  /// Fused: ONE pyramid dispatch for every level (each workgroup builds its tile of every level,
  /// halos included, in shared memory) instead of a dispatch and a barrier per level. Its halos cost
  /// extra reads of level 0 (×1.36 with the 16 × 16 tiles of a 48 KiB GPU at 3 levels, against ×1.24
  /// for the level-1 dispatch; from host memory when level 0 is read from the upload buffer) for
  /// two dependent dispatches fewer; Level1ThenFused keeps the level-1 dispatch's reads and saves
  /// one. Levels until a GPU run shows which wins (frontend_vulkan_bench --pyramid).
  PyramidMode pyramid = PyramidMode::Levels;
  /// The fused dispatch's tile (pixels of its coarsest level); 0 × 0: the one FusedPyramidShape
  /// picks (fewest halo reads). Larger tiles read fewer halos but give fewer workgroups (EuRoC at
  /// 16 × 16: 48), so the benchmark can try others (--fused-tile); it must fit shared memory.
  uint32_t fused_tile_width = 0;
  uint32_t fused_tile_height = 0;
  KeepWarmOptions keep_warm = {};
};

/// Pixel format of images written in place (VulkanFrontend::input_images / input_images8).
enum class InputFormat {
  Gray16,  ///< Basalt's 16-bit pixels
  Gray8,   ///< 8-bit pixels, taken as v << 8 (what Basalt makes of 8-bit images): half the bytes to move
};

}  // namespace vkvio::frontend::vulkan
