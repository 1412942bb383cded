// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <vector>

#include "vkvio/core/image.hpp"

namespace vkvio {

/// One synchronised multi-camera frame: every camera's image at the same time.
struct FrameSet {
  int64_t t_ns = 0;
  std::size_t frame_index = 0;  ///< position in the dataset's frame list, from 0
  std::vector<Image16> images;  ///< one per camera; an empty image means "missing"

  [[nodiscard]] std::size_t num_cameras() const { return images.size(); }
};

}  // namespace vkvio
