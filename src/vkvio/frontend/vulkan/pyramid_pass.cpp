// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/pyramid_pass.hpp"

#include <algorithm>
#include <span>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/vulkan/shaders.hpp"
#include "vkvio/frontend/vulkan/shaders/include/pass_params.h"

namespace vkvio::frontend::vulkan {

static_assert(sizeof(PyramidParams) == 32 && sizeof(PyramidPush) == 20,
              "must match PyramidParams / PyramidPush in pass_params.h as seen by GLSL");

PyramidPass::PyramidPass(const gpu::Context& context, uint32_t tile_width, uint32_t tile_height, PyramidMode mode,
                         std::optional<FusedPyramidShape> fused_tile)
    : context_(&context),
      tile_width_(tile_width),
      tile_height_(tile_height),
      mode_(mode),
      fused_tile_(fused_tile),
      pipeline_(context, {shaders::downsample_pyramid(), 4, sizeof(PyramidPush), {tile_width, tile_height}}) {
  const uint64_t shared_bytes = uint64_t{4} * (2 * tile_height + 3) * (tile_width + 2 * tile_width + 3);
  if (tile_width * tile_height > context.info().max_workgroup_invocations ||
      shared_bytes > context.info().shared_memory_bytes) {
    throw Error(fmt::format("GPU '{}' lacks room for a {}x{} pyramid tile ({} invocations, {} B shared memory)",
                            context.info().name, tile_width, tile_height, context.info().max_workgroup_invocations,
                            context.info().shared_memory_bytes));
  }
}

PyramidPass::Bindings PyramidPass::make_bindings(const gpu::Buffer& atlas, const PyramidAtlas& layout,
                                                 const std::vector<uint32_t>& bases, const gpu::Buffer* upload,
                                                 const gpu::Buffer* occupancy) const {
  VKVIO_ENSURE(!bases.empty(), "pyramid bindings need at least one atlas base");
  std::vector<PyramidParams> table;
  for (const uint32_t base : bases) {
    for (int level = 1; level < layout.num_levels(); ++level) {
      for (int camera = 0; camera < layout.num_cameras(); ++camera) {
        PyramidParams p{};
        p.src_offset = base + layout.level_offset(camera, level - 1);
        p.src_width = static_cast<uint32_t>(layout.width(camera, level - 1));
        p.src_height = static_cast<uint32_t>(layout.height(camera, level - 1));
        p.dst_offset = base + layout.level_offset(camera, level);
        p.dst_width = static_cast<uint32_t>(layout.width(camera, level));
        p.dst_height = static_cast<uint32_t>(layout.height(camera, level));
        p.upload_offset = static_cast<uint32_t>(layout.level0_upload_offset_bytes(camera) / sizeof(uint16_t));
        table.push_back(p);
      }
    }
  }
  if (table.empty()) table.push_back({});  // one level only: nothing to dispatch, but a valid buffer
  Bindings b;
  b.layout = layout;
  b.num_bases = bases.size();
  b.table = gpu::make_device_buffer(*context_, std::as_bytes(std::span<const PyramidParams>(table)), "pyramid table");
  b.set = gpu::DescriptorSet(
      *context_, pipeline_,
      {atlas, b.table, upload != nullptr ? *upload : atlas, occupancy != nullptr ? *occupancy : atlas});
  const int first_level = mode_ == PyramidMode::Level1ThenFused ? 1 : 0;
  std::optional<FusedPyramidShape> shape =
      mode_ != PyramidMode::Levels ? fused_shape(context_->info(), layout, first_level) : std::nullopt;
  if (shape && fused_tile_) {
    shape->tile_width = fused_tile_->tile_width;
    shape->tile_height = fused_tile_->tile_height;
    if (fused_tile_->invocations != 0) shape->invocations = fused_tile_->invocations;
    shape->shared_bytes = FusedPyramidShape::shared_bytes_for(shape->tile_width, shape->tile_height,
                                                              layout.num_levels() - 1 - first_level);
    const gpu::DeviceInfo& info = context_->info();
    if (shape->shared_bytes > info.shared_memory_bytes || shape->invocations > info.max_workgroup_invocations) {
      throw Error(
          fmt::format("fused pyramid tile {}x{} ({} levels) needs {} B of shared memory and {} invocations; "
                      "GPU '{}' has {} B and {}",
                      shape->tile_width, shape->tile_height, layout.num_levels() - 1 - first_level, shape->shared_bytes,
                      shape->invocations, info.name, info.shared_memory_bytes, info.max_workgroup_invocations));
    }
  }
  if (shape) {
    // The same bindings and push constants as pipeline_: the set made for it serves this one too.
    b.fused_shape = *shape;
    b.fused_first_level = first_level;
    b.fused = std::make_unique<gpu::ComputePipeline>(
        *context_,
        gpu::ComputePipelineDesc{shaders::fused_pyramid(),
                                 4,
                                 sizeof(PyramidPush),
                                 {shape->tile_width, shape->tile_height,
                                  static_cast<uint32_t>(layout.num_levels() - 1 - first_level), shape->invocations}});
  }
  return b;
}

std::optional<FusedPyramidShape> PyramidPass::fused_shape(const gpu::DeviceInfo& device, const PyramidAtlas& layout,
                                                          int first_level) {
  const int top = layout.num_levels() - 1;
  if (top - first_level < 1) return std::nullopt;
  for (int camera = 0; camera < layout.num_cameras(); ++camera) {
    if (layout.width(camera, top) < 1 || layout.height(camera, top) < 1) return std::nullopt;
  }
  return FusedPyramidShape::choose(device, top - first_level);
}

bool PyramidPass::can_read_level0_from_upload(const PyramidAtlas& layout) {
  if (layout.num_levels() < 2) return false;
  for (int camera = 0; camera < layout.num_cameras(); ++camera) {
    if (layout.width(camera, 1) < 1 || layout.height(camera, 1) < 1) return false;
  }
  return true;
}

void PyramidPass::record(gpu::CommandRecorder& recorder, const Bindings& bindings) const {
  record(recorder, bindings, RecordOptions{});
}

void PyramidPass::record(gpu::CommandRecorder& recorder, const Bindings& bindings, const RecordOptions& options) const {
  VKVIO_ENSURE(options.base < bindings.num_bases, "pyramid base {} of {}", options.base, bindings.num_bases);
  VKVIO_ENSURE(!options.level0_from_upload || can_read_level0_from_upload(bindings.layout),
               "level 0 from the upload buffer needs a level 1 of every camera");
  VKVIO_ENSURE(!options.level0_8bit || options.level0_from_upload, "8-bit level 0 is read only from the upload buffer");
  if (!bindings.fused) {
    record_levels(recorder, bindings, options, bindings.layout.num_levels() - 1);
    return;
  }
  if (bindings.fused_first_level > 0) record_levels(recorder, bindings, options, bindings.fused_first_level);
  record_fused(recorder, bindings, options);
}

void PyramidPass::record_fused(gpu::CommandRecorder& recorder, const Bindings& bindings,
                               const RecordOptions& options) const {
  const PyramidAtlas& layout = bindings.layout;
  const int top = layout.num_levels() - 1;
  const auto num_cameras = static_cast<uint32_t>(layout.num_cameras());
  const FusedPyramidShape& shape = bindings.fused_shape;
  const auto tiles = [&](int camera) {
    return std::pair<uint32_t, uint32_t>(
        (static_cast<uint32_t>(layout.width(camera, top)) + shape.tile_width - 1) / shape.tile_width,
        (static_cast<uint32_t>(layout.height(camera, top)) + shape.tile_height - 1) / shape.tile_height);
  };
  PyramidPush push{};
  const auto first_level = static_cast<std::size_t>(bindings.fused_first_level);
  push.first_entry = static_cast<uint32_t>((options.base * static_cast<std::size_t>(top) + first_level) * num_cameras);
  if (first_level == 0) {  // else the level-1 dispatch has read level 0 and copied the seeds
    push.level0_from_upload = options.level0_from_upload ? (options.level0_8bit ? 2u : 1u) : 0u;
    push.seed_words = options.seed_words;
    push.seed_first_word = options.seed_first_word;
  }
  push.level_stride = num_cameras;
  if (options.batch_cameras) {
    uint32_t groups_x = 0, groups_y = 0;
    for (int camera = 0; camera < layout.num_cameras(); ++camera) {
      groups_x = std::max(groups_x, tiles(camera).first);
      groups_y = std::max(groups_y, tiles(camera).second);
    }
    recorder.dispatch(*bindings.fused, bindings.set, push, groups_x, groups_y, num_cameras);
  } else {
    const uint32_t first_entry = push.first_entry;
    for (uint32_t camera = 0; camera < num_cameras; ++camera) {
      push.first_entry = first_entry + camera;
      const auto [groups_x, groups_y] = tiles(static_cast<int>(camera));
      recorder.dispatch(*bindings.fused, bindings.set, push, groups_x, groups_y);
      push.seed_words = 0;  // copied once, by the first camera's dispatch
    }
  }
  recorder.compute_barrier();
}

void PyramidPass::record_levels(gpu::CommandRecorder& recorder, const Bindings& bindings, const RecordOptions& options,
                                int last_level) const {
  const PyramidAtlas& layout = bindings.layout;
  const auto num_cameras = static_cast<uint32_t>(layout.num_cameras());
  const auto tiles = [&](int camera, int level) {
    return std::pair<uint32_t, uint32_t>(
        (static_cast<uint32_t>(layout.width(camera, level)) + tile_width_ - 1) / tile_width_,
        (static_cast<uint32_t>(layout.height(camera, level)) + tile_height_ - 1) / tile_height_);
  };
  for (int level = 1; level <= last_level; ++level) {
    const uint32_t first_entry = static_cast<uint32_t>(
        (options.base * static_cast<std::size_t>(layout.num_levels() - 1) + static_cast<std::size_t>(level - 1)) *
        num_cameras);
    PyramidPush push{};
    if (level == 1) {
      push.level0_from_upload = options.level0_from_upload ? (options.level0_8bit ? 2u : 1u) : 0u;
      push.seed_words = options.seed_words;
      push.seed_first_word = options.seed_first_word;
    }
    if (options.batch_cameras) {
      uint32_t groups_x = 0, groups_y = 0;
      for (int camera = 0; camera < layout.num_cameras(); ++camera) {
        groups_x = std::max(groups_x, tiles(camera, level).first);
        groups_y = std::max(groups_y, tiles(camera, level).second);
      }
      push.first_entry = first_entry;
      // A level of 0 pixels everywhere still copies the seeds (one workgroup; its tile exits).
      if (push.seed_words != 0) groups_x = std::max(groups_x, 1u), groups_y = std::max(groups_y, 1u);
      recorder.dispatch(pipeline_, bindings.set, push, groups_x, groups_y, num_cameras);
    } else {
      for (uint32_t camera = 0; camera < num_cameras; ++camera) {
        push.first_entry = first_entry + camera;
        auto [groups_x, groups_y] = tiles(static_cast<int>(camera), level);
        if (push.seed_words != 0) groups_x = std::max(groups_x, 1u), groups_y = std::max(groups_y, 1u);
        recorder.dispatch(pipeline_, bindings.set, push, groups_x, groups_y);
        push.seed_words = 0;  // copied once, by the first camera's dispatch
      }
    }
    recorder.compute_barrier();
  }
}

}  // namespace vkvio::frontend::vulkan
