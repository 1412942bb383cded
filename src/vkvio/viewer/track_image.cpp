// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/track_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>

namespace vkvio::viewer {
namespace {

using Colour = std::array<uint8_t, 3>;

void put(RgbImage& out, int x, int y, const Colour& c) {
  if (x < 0 || y < 0 || x >= out.width || y >= out.height) return;
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(x)) * 3;
  out.rgb[i] = c[0];
  out.rgb[i + 1] = c[1];
  out.rgb[i + 2] = c[2];
}

void line(RgbImage& out, const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Colour& c) {
  const float steps = std::max(1.0f, std::ceil((b - a).lpNorm<Eigen::Infinity>()));
  if (!(steps < 4096.0f)) return;  // a far jump is a lost track, not worth a long line
  for (int s = 0; s <= static_cast<int>(steps); ++s) {
    const Eigen::Vector2f p = a + (b - a) * (static_cast<float>(s) / steps);
    put(out, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), c);
  }
}

void ring(RgbImage& out, const Eigen::Vector2f& centre, const Colour& c) {
  const int cx = static_cast<int>(std::lround(centre.x()));
  const int cy = static_cast<int>(std::lround(centre.y()));
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      const int d2 = dx * dx + dy * dy;
      if (d2 >= 4 && d2 <= 10) put(out, cx + dx, cy + dy, c);
    }
  }
}

}  // namespace

void TrackImage::update(const std::vector<Keypoint>& keypoints) {
  std::unordered_set<KeypointId> alive;
  for (const Keypoint& kp : keypoints) {
    alive.insert(kp.id);
    auto& h = history_[kp.id];
    h.push_back(kp.px);
    if (h.size() > kHistory) h.pop_front();
  }
  for (auto it = history_.begin(); it != history_.end();) {
    it = alive.count(it->first) == 0 ? history_.erase(it) : std::next(it);
  }
  current_ = keypoints;
}

RgbImage TrackImage::draw(const Image16& image) const {
  RgbImage out;
  out.width = image.width();
  out.height = image.height();
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  for (std::size_t i = 0; i < image.pixels().size(); ++i) {
    const auto grey = static_cast<uint8_t>(image.pixels()[i] >> 8);
    out.rgb[3 * i] = out.rgb[3 * i + 1] = out.rgb[3 * i + 2] = grey;
  }
  const Colour tracked{40, 230, 60};
  const Colour fresh{240, 50, 40};
  for (const Keypoint& kp : current_) {
    const auto h = history_.find(kp.id);
    const bool is_new = h == history_.end() || h->second.size() <= 1;
    if (!is_new) {
      for (std::size_t k = 1; k < h->second.size(); ++k) line(out, h->second[k - 1], h->second[k], tracked);
    }
    ring(out, kp.px, is_new ? fresh : tracked);
  }
  return out;
}

}  // namespace vkvio::viewer
