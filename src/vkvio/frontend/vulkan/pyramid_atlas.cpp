// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/pyramid_atlas.hpp"

#include "vkvio/core/error.hpp"

namespace vkvio::frontend::vulkan {

PyramidAtlas::PyramidAtlas(const std::vector<std::pair<int, int>>& sizes, int num_levels) : num_levels_(num_levels) {
  VKVIO_ENSURE(num_levels >= 1 && num_levels <= kMaxLevels, "{} pyramid levels (1..{} supported)", num_levels,
               kMaxLevels);
  uint64_t offset = 0;
  for (const auto& [w, h] : sizes) {
    VKVIO_ENSURE(w > 0 && h > 0, "camera image size {}x{}", w, h);
    widths_.push_back(w);
    heights_.push_back(h);
    for (int l = 0; l < num_levels; ++l) {
      offsets_.push_back(static_cast<uint32_t>(offset));
      const uint64_t elements = static_cast<uint64_t>(w >> l) * static_cast<uint64_t>(h >> l);
      offset += (elements + 63) / 64 * 64;  // 128-byte aligned levels
    }
  }
  VKVIO_ENSURE(offset < (uint64_t{1} << 31), "pyramid atlas of {} elements is too large", offset);
  total_elements_ = offset;
}

uint32_t PyramidAtlas::level_offset(int camera, int level) const {
  VKVIO_ENSURE(camera >= 0 && camera < num_cameras() && level >= 0 && level < num_levels_,
               "camera {} level {} out of range ({} cameras, {} levels)", camera, level, num_cameras(), num_levels_);
  return offsets_[static_cast<std::size_t>(camera * num_levels_ + level)];
}

uint64_t PyramidAtlas::level0_upload_offset_bytes(int camera) const {
  uint64_t bytes = 0;
  for (int c = 0; c < camera; ++c) {
    bytes += static_cast<uint64_t>(width(c)) * static_cast<uint64_t>(height(c)) * sizeof(uint16_t);
  }
  return bytes;
}

uint64_t PyramidAtlas::level0_upload_bytes() const { return level0_upload_offset_bytes(num_cameras()); }

}  // namespace vkvio::frontend::vulkan
