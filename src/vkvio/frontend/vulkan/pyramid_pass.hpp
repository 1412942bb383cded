// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>
#include <vector>

#include "vkvio/frontend/vulkan/fused_pyramid_shape.hpp"
#include "vkvio/frontend/vulkan/pyramid_atlas.hpp"
#include "vkvio/frontend/vulkan/vulkan_tuning.hpp"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/compute_pipeline.hpp"
#include "vkvio/gpu/context.hpp"

namespace vkvio::frontend::vulkan {

/// Builds levels 1.. of every camera's pyramid in an atlas: one dispatch per level covering every
/// camera (or, unbatched, one per level and camera), a barrier between levels (each level reads the
/// previous one). Level 0 is either already in the atlas or read by the level-1 dispatch straight
/// from the upload buffer, which then also writes it into the atlas.
/// Fused: ONE dispatch (or, unbatched, one per camera) builds every level (fused_pyramid.comp), where
/// the layout and the device allow it (Bindings::fused); else the per-level dispatches.
/// Level1ThenFused: the level-1 dispatch, then one fused dispatch for levels 2.. from level 1.
class PyramidPass {
 public:
  /// `tile_width` × `tile_height`: the per-level dispatches' tiles (of the level they write).
  /// `fused_tile`: the fused dispatch's shape instead of the one fused_shape picks (tests: other
  /// tiles than the device's; invocations 0: the device's); it must fit the device.
  PyramidPass(const gpu::Context& context, uint32_t tile_width, uint32_t tile_height,
              PyramidMode mode = PyramidMode::Levels, std::optional<FusedPyramidShape> fused_tile = std::nullopt);

  /// What record() reads for one atlas layout: the per (base, level, camera) table, in device memory
  /// (written once here), and the descriptor set. Make them at start-up.
  struct Bindings {
    PyramidAtlas layout;
    std::size_t num_bases = 0;
    gpu::Buffer table;
    gpu::DescriptorSet set;
    /// The fused dispatch's pipeline (specialised for the layout's levels) and shape; null when the
    /// pass is not fused or cannot be for this layout (see fused_shape), which then records levels.
    std::unique_ptr<gpu::ComputePipeline> fused;
    FusedPyramidShape fused_shape;
    int fused_first_level = 0;  ///< the level the fused dispatch reads (1: after the level-1 dispatch)
  };
  /// `bases`: element offsets in `atlas` where a copy of `layout` starts (e.g. two frames' pyramids).
  /// `upload` holds level 0 of every camera packed as PyramidAtlas::level0_upload_offset_bytes says
  /// (and the occupancy seeds); `upload` and `occupancy` are needed only for level0_from_upload and
  /// seed copies (without them the atlas stands in and those options must stay off).
  [[nodiscard]] Bindings make_bindings(const gpu::Buffer& atlas, const PyramidAtlas& layout,
                                       const std::vector<uint32_t>& bases = {0}, const gpu::Buffer* upload = nullptr,
                                       const gpu::Buffer* occupancy = nullptr) const;

  struct RecordOptions {
    std::size_t base = 0;             ///< which of the bindings' bases
    bool batch_cameras = true;        ///< one dispatch per level for every camera (else one per camera)
    bool level0_from_upload = false;  ///< see can_read_level0_from_upload
    bool level0_8bit = false;         ///< with level0_from_upload: 8-bit pixels (each camera's at the
                                      ///< byte where its 16-bit image would start), widened as v << 8
    uint32_t seed_words = 0;          ///< words the level-1 dispatch copies from upload to occupancy
    uint32_t seed_first_word = 0;     ///< where they start in the upload buffer (32-bit words)
  };
  /// Records the level dispatches (level 0 must be visible to compute unless read from the upload
  /// buffer) ending with a compute barrier.
  void record(gpu::CommandRecorder& recorder, const Bindings& bindings, const RecordOptions& options) const;
  /// Level 0 already in the atlas, base 0, batched.
  void record(gpu::CommandRecorder& recorder, const Bindings& bindings) const;

  /// Whether the level-1 dispatch can write level 0: every camera has a level 1 of at least one
  /// pixel (a camera with none would never get its level 0 written).
  [[nodiscard]] static bool can_read_level0_from_upload(const PyramidAtlas& layout);

  /// The shape of a fused dispatch from level `first_level` up for `layout` on `device`: none when
  /// the layout has no level above it, a camera's coarsest level has no pixel (no workgroup would
  /// own its finer pixels) or the tile's shared memory does not fit even at 1 × 1 (many levels).
  [[nodiscard]] static std::optional<FusedPyramidShape> fused_shape(const gpu::DeviceInfo& device,
                                                                    const PyramidAtlas& layout, int first_level = 0);

 private:
  const gpu::Context* context_;
  uint32_t tile_width_;
  uint32_t tile_height_;
  PyramidMode mode_;
  std::optional<FusedPyramidShape> fused_tile_;
  gpu::ComputePipeline pipeline_;

  /// Levels 1..last_level.
  void record_levels(gpu::CommandRecorder& recorder, const Bindings& bindings, const RecordOptions& options,
                     int last_level) const;
  void record_fused(gpu::CommandRecorder& recorder, const Bindings& bindings, const RecordOptions& options) const;
};

}  // namespace vkvio::frontend::vulkan
