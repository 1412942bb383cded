// SPDX-License-Identifier: BSD-3-Clause
// Camera 0's image with the frontend's tracks drawn, for people to look at (the MCAP export's
// image channel and the live viewer): each keypoint with the last positions of its track, green
// when tracked from an earlier frame, red when new in this one.
#pragma once

#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "vkvio/core/image.hpp"
#include "vkvio/core/observations.hpp"

namespace vkvio::viewer {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  ///< width × height × 3, rows top to bottom
};

class TrackImage {
 public:
  /// Remembers the keypoints' positions (call for every frame, drawn or not, in frame order).
  void update(const std::vector<Keypoint>& keypoints);
  /// `image` (16-bit grey) as RGB with the tracks of the keypoints given to the last update().
  [[nodiscard]] RgbImage draw(const Image16& image) const;

 private:
  static constexpr std::size_t kHistory = 10;
  std::unordered_map<KeypointId, std::deque<Eigen::Vector2f>> history_;
  std::vector<Keypoint> current_;
};

}  // namespace vkvio::viewer
