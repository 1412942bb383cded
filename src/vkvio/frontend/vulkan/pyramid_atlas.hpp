// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <vector>

#include "vkvio/core/image.hpp"

namespace vkvio::frontend::vulkan {

/// Where each pyramid level of each camera lives in one uint16 atlas buffer: level l of camera c
/// is a tightly packed (w_c >> l) × (h_c >> l) image starting at element level_offset(c, l); a
/// camera's levels are consecutive, each 64-element aligned (track_patches.comp relies on it).
class PyramidAtlas {
 public:
  static constexpr int kMaxLevels = 8;  ///< level 0 + up to 7 reductions

  PyramidAtlas() = default;
  /// `sizes` = per camera (width, height) of level 0; `num_levels` counts level 0.
  PyramidAtlas(const std::vector<std::pair<int, int>>& sizes, int num_levels);

  [[nodiscard]] int num_cameras() const { return static_cast<int>(widths_.size()); }
  [[nodiscard]] int num_levels() const { return num_levels_; }
  [[nodiscard]] uint32_t level_offset(int camera, int level) const;
  [[nodiscard]] int width(int camera, int level = 0) const {
    return widths_[static_cast<std::size_t>(camera)] >> level;
  }
  [[nodiscard]] int height(int camera, int level = 0) const {
    return heights_[static_cast<std::size_t>(camera)] >> level;
  }
  [[nodiscard]] uint64_t total_elements() const { return total_elements_; }
  [[nodiscard]] uint64_t total_bytes() const { return total_elements_ * sizeof(uint16_t); }
  /// Bytes of level 0 of all cameras packed one after the other (the upload layout).
  [[nodiscard]] uint64_t level0_upload_offset_bytes(int camera) const;
  [[nodiscard]] uint64_t level0_upload_bytes() const;

 private:
  int num_levels_ = 0;
  std::vector<int> widths_;
  std::vector<int> heights_;
  std::vector<uint32_t> offsets_;  ///< camera * num_levels + level
  uint64_t total_elements_ = 0;
};

}  // namespace vkvio::frontend::vulkan
