// SPDX-License-Identifier: BSD-3-Clause
// Test-only helpers of the Vulkan frontend's parity tests: test images (random textured, the real
// EuRoC frames of data/ and the real KITTI frames of ../shared/data) and a GPU pyramid builder that reads every level
// back.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <vector>

#include "test_data.hpp"
#include "test_rigs.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/image.hpp"
#include "vkvio/frontend/vulkan/pyramid_atlas.hpp"
#include "vkvio/frontend/vulkan/pyramid_pass.hpp"
#include "vkvio/gpu/gpu_test_support.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::frontend::vulkan::test {

/// A textured random image: smoothed noise plus bright and dark rectangles (FAST corners), full 16-bit
/// range so the low byte matters for the pyramid and the high byte for FAST.
inline Image16 random_textured_image(int width, int height, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(0, 65535);
  Image16 image(width, height);
  std::vector<float> raw(static_cast<std::size_t>(width) * height);
  for (auto& v : raw) v = static_cast<float>(noise(rng));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      // 3-tap box along x keeps texture but makes gradients trackable.
      const float a = raw[static_cast<std::size_t>(y) * width + std::max(0, x - 1)];
      const float b = raw[static_cast<std::size_t>(y) * width + x];
      const float c = raw[static_cast<std::size_t>(y) * width + std::min(width - 1, x + 1)];
      image(x, y) = static_cast<uint16_t>((a + b + c) / 3.0f);
    }
  }
  std::uniform_int_distribution<int> px(0, std::max(0, width - 1));
  std::uniform_int_distribution<int> py(0, std::max(0, height - 1));
  std::uniform_int_distribution<int> size(3, 25);
  const int rects = width * height / 400;
  for (int i = 0; i < rects; ++i) {
    const int x0 = px(rng), y0 = py(rng), w = size(rng), h = size(rng);
    const uint16_t value = static_cast<uint16_t>(noise(rng) < 32768 ? noise(rng) / 8 : 65535 - noise(rng) / 8);
    for (int y = y0; y < std::min(height, y0 + h); ++y) {
      for (int x = x0; x < std::min(width, x0 + w); ++x) image(x, y) = value;
    }
  }
  return image;
}

/// The sorted PNG files of one camera folder.
inline std::vector<std::filesystem::path> png_files(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(folder)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".png") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline std::filesystem::path euroc_camera_dir(int camera) {
  return vkvio::test::real_euroc_dir() / "mav0" / (camera == 0 ? "cam0" : "cam1") / "data";
}
inline std::filesystem::path kitti_camera_dir(int camera) {
  return vkvio::test::shared_kitti_dir() / (camera == 0 ? "image_00" : "image_01") / "data";
}
/// The `width`×`height` window of `image` at (x0, y0): real pixels at other sizes than the camera's.
inline Image16 crop(const Image16& image, int x0, int y0, int width, int height) {
  Image16 out(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) out(x, y) = image(x0 + x, y0 + y);
  }
  return out;
}
inline Image16 euroc_frame(int camera, int index) {
  return io::read_png_as_u16(png_files(euroc_camera_dir(camera)).at(static_cast<std::size_t>(index)));
}
inline Image16 kitti_frame(int camera, int index) {
  return io::read_png_as_u16(png_files(kitti_camera_dir(camera)).at(static_cast<std::size_t>(index)));
}

using vkvio::test::euroc_ds_calibration;
using vkvio::test::kitti_calibration;
using vkvio::test::pinhole_rig;

/// Frames `indices` of the EuRoC or KITTI stereo pair as FrameSets.
inline std::vector<FrameSet> real_stereo_frames(bool kitti, const std::vector<int>& indices) {
  std::vector<FrameSet> frames;
  for (int i : indices) {
    FrameSet set;
    set.t_ns = static_cast<int64_t>(i) * 50'000'000;
    set.frame_index = static_cast<std::size_t>(i);
    for (int cam = 0; cam < 2; ++cam) set.images.push_back(kitti ? kitti_frame(cam, i) : euroc_frame(cam, i));
    frames.push_back(std::move(set));
  }
  return frames;
}

/// A synthetic sequence: one random textured scene seen by `num_cameras` cameras, camera c shifted
/// by 6·c px (disparity), the whole scene moving by (2, 1) px per frame.
inline std::vector<FrameSet> synthetic_frames(int num_cameras, int width, int height, int num_frames) {
  const Image16 scene = random_textured_image(width + 64, height + 64, 77);
  std::vector<FrameSet> frames;
  for (int f = 0; f < num_frames; ++f) {
    FrameSet set;
    set.t_ns = f * 50'000'000;
    set.frame_index = static_cast<std::size_t>(f);
    for (int c = 0; c < num_cameras; ++c) {
      Image16 image(width, height);
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) image(x, y) = scene(x + 24 + 6 * c - 2 * f, y + 24 - f);
      }
      set.images.push_back(std::move(image));
    }
    frames.push_back(std::move(set));
  }
  return frames;
}

/// How gpu_pyramids drives the pass (the frontend's two ways, batched or per camera).
struct PyramidBuild {
  bool batch_cameras = true;
  bool level0_from_upload = false;  ///< level 1 reads level 0 from the upload buffer and writes it
  bool level0_8bit = false;         ///< ... as 8-bit pixels (the images' high bytes; low bytes must be 0)
  /// Words the level-1 dispatch copies from the upload buffer into an occupancy buffer; what arrived
  /// is returned in `seeds_out`.
  std::vector<uint32_t> seeds;
  std::vector<uint32_t>* seeds_out = nullptr;
  PyramidMode mode = PyramidMode::Levels;       ///< a fused mode falls back to levels where it cannot
  std::optional<FusedPyramidShape> fused_tile;  ///< ... with this tile instead of the device's
  bool* fused_used = nullptr;                   ///< out: whether the fused dispatch ran
};

/// Builds pyramids of several images on the GPU (one atlas, one submit) and reads every level back.
/// The atlas starts filled with 0xABCD, so that a level-0 pixel the pass never wrote shows.
inline std::vector<std::vector<Image16>> gpu_pyramids(const gpu::Context& context, const std::vector<Image16>& images,
                                                      int num_levels, uint32_t tile_width, uint32_t tile_height,
                                                      const PyramidBuild& how = {}) {
  std::vector<std::pair<int, int>> sizes;
  for (const auto& image : images) sizes.emplace_back(image.width(), image.height());
  const PyramidAtlas layout(sizes, num_levels);
  const uint64_t seeds_offset = (layout.level0_upload_bytes() + 3) / 4 * 4;
  const uint64_t seeds_bytes = std::max<uint64_t>(4, how.seeds.size() * 4);
  gpu::Buffer atlas(context, layout.total_bytes(), gpu::MemoryDomain::DeviceLocal, "atlas");
  gpu::Buffer upload(context, seeds_offset + seeds_bytes, gpu::MemoryDomain::Upload, "upload");
  gpu::Buffer occupancy(context, seeds_bytes, gpu::MemoryDomain::DeviceLocal, "occupancy");
  gpu::Buffer readback(context, layout.total_bytes() + seeds_bytes, gpu::MemoryDomain::Readback, "readback");
  PyramidPass pass(context, tile_width, tile_height, how.mode, how.fused_tile);
  const PyramidPass::Bindings bindings = pass.make_bindings(atlas, layout, {0}, &upload, &occupancy);
  if (how.fused_used != nullptr) *how.fused_used = bindings.fused != nullptr;
  gpu::CommandRecorder recorder(context);
  recorder.begin();
  recorder.fill(atlas, 0xABCDABCDu);
  recorder.fill(occupancy, 0);
  recorder.transfer_barrier();  // the level-0 copies land on the fill
  recorder.transfer_to_compute_barrier();
  for (std::size_t c = 0; c < images.size(); ++c) {
    const auto bytes = images[c].size() * sizeof(uint16_t);
    std::byte* destination = upload.mapped().data() + layout.level0_upload_offset_bytes(static_cast<int>(c));
    if (how.level0_8bit) {
      for (std::size_t i = 0; i < images[c].size(); ++i) destination[i] = std::byte(images[c].data()[i] >> 8);
    } else {
      std::memcpy(destination, images[c].data(), bytes);
    }
    if (!how.level0_from_upload) {
      recorder.copy(upload, atlas, bytes, layout.level0_upload_offset_bytes(static_cast<int>(c)),
                    uint64_t{layout.level_offset(static_cast<int>(c), 0)} * 2);
    }
  }
  if (!how.seeds.empty()) std::memcpy(upload.mapped().data() + seeds_offset, how.seeds.data(), how.seeds.size() * 4);
  recorder.transfer_to_compute_barrier();
  PyramidPass::RecordOptions options;
  options.batch_cameras = how.batch_cameras;
  options.level0_from_upload = how.level0_from_upload;
  options.level0_8bit = how.level0_8bit;
  options.seed_words = static_cast<uint32_t>(how.seeds.size());
  options.seed_first_word = static_cast<uint32_t>(seeds_offset / 4);
  pass.record(recorder, bindings, options);
  recorder.compute_to_transfer_barrier();
  recorder.copy(atlas, readback, layout.total_bytes());
  recorder.copy(occupancy, readback, seeds_bytes, 0, layout.total_bytes());
  recorder.to_host_barrier();
  recorder.end();
  recorder.submit_and_wait();
  readback.invalidate();
  const auto* data = readback.mapped_as<const uint16_t>().data();
  std::vector<std::vector<Image16>> out(images.size());
  for (int c = 0; c < static_cast<int>(images.size()); ++c) {
    for (int l = 0; l < num_levels; ++l) {
      Image16 level(layout.width(c, l), layout.height(c, l));
      std::memcpy(level.data(), data + layout.level_offset(c, l), level.size() * sizeof(uint16_t));
      out[static_cast<std::size_t>(c)].push_back(std::move(level));
    }
  }
  if (how.seeds_out != nullptr) {
    how.seeds_out->resize(how.seeds.size());
    std::memcpy(how.seeds_out->data(), readback.mapped().data() + layout.total_bytes(), how.seeds.size() * 4);
  }
  return out;
}

}  // namespace vkvio::frontend::vulkan::test
