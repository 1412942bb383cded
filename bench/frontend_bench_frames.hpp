// SPDX-License-Identifier: BSD-3-Clause
// The frames frontend_vulkan_bench times: the real EuRoC stereo frames played forth and back, or
// textured synthetic rigs of other sizes (tiles of the real photos in ../shared/data/textures,
// moving by a few pixels per frame so that tracking does real work).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/core/frame_set.hpp"

namespace vkvio::bench {

/// One row set of the benchmark: a rig size, real EuRoC frames or a synthetic texture.
struct Case {
  std::string name;
  int cameras = 2;
  int width = 0;
  int height = 0;
  bool real_euroc = false;
};

/// `count` frames of the case, 50 ms apart; throws vkvio::Error naming the folder when the frames
/// or textures are not under `shared_dir`.
std::vector<FrameSet> make_frames(const Case& c, const std::filesystem::path& shared_dir, int count);

/// Whether every pixel of every frame has a zero low byte (8-bit content stored as 16 bits).
bool all_eight_bit(const std::vector<FrameSet>& frames);

}  // namespace vkvio::bench
