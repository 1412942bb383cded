// SPDX-License-Identifier: BSD-3-Clause
#include "track_drawing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>

#include "vkvio/io/png_io.hpp"

namespace vkvio::app {
namespace {

using Rgb = std::array<uint8_t, 3>;
constexpr Rgb kTracked{40, 230, 40};
constexpr Rgb kNew{255, 40, 40};
constexpr Rgb kStereo{40, 220, 255};
constexpr Rgb kTrail{230, 230, 40};

struct Canvas {
  int width;
  int height;
  std::vector<uint8_t> rgb;
  void put(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::copy(c.begin(), c.end(), rgb.begin() + (static_cast<std::ptrdiff_t>(y) * width + x) * 3);
  }
  void line(Eigen::Vector2f a, Eigen::Vector2f b, const Rgb& c) {
    const int steps = static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff())) + 1;
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector2f p = a + (b - a) * (static_cast<float>(i) / static_cast<float>(steps));
      put(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), c);
    }
  }
  void marker(Eigen::Vector2f p, const Rgb& c) {
    const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
    for (int d = -3; d <= 3; ++d) {
      put(x + d, y - 3, c);
      put(x + d, y + 3, c);
      put(x - 3, y + d, c);
      put(x + 3, y + d, c);
    }
  }
};

}  // namespace

void TrackDrawer::update(const FrameObservations& observations) {
  history_.resize(std::max(history_.size(), observations.cams.size()));
  for (std::size_t cam = 0; cam < observations.cams.size(); ++cam) {
    std::unordered_map<KeypointId, std::deque<Eigen::Vector2f>> next;
    for (const Keypoint& kp : observations.cams[cam]) {
      auto it = history_[cam].find(kp.id);
      std::deque<Eigen::Vector2f> trail =
          it != history_[cam].end() ? std::move(it->second) : std::deque<Eigen::Vector2f>{};
      trail.push_back(kp.px);
      if (trail.size() > kHistory) trail.pop_front();
      next.emplace(kp.id, std::move(trail));
    }
    history_[cam] = std::move(next);
  }
}

void TrackDrawer::draw(const FrameSet& frames, const FrameObservations& observations,
                       const std::filesystem::path& path) const {
  int width = 0, height = 0;
  std::vector<int> x_offset;
  for (const Image16& image : frames.images) {
    x_offset.push_back(width);
    width += image.width();
    height = std::max(height, image.height());
  }
  Canvas canvas{width, height, std::vector<uint8_t>(static_cast<std::size_t>(width) * height * 3, 0)};
  for (std::size_t cam = 0; cam < frames.images.size(); ++cam) {
    const Image16& image = frames.images[cam];
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const auto g = static_cast<uint8_t>(image(x, y) >> 8);
        canvas.put(x + x_offset[cam], y, {g, g, g});
      }
    }
  }
  std::unordered_set<KeypointId> in_cam0;
  if (!observations.cams.empty()) {
    for (const Keypoint& kp : observations.cams[0]) in_cam0.insert(kp.id);
  }
  for (std::size_t cam = 0; cam < observations.cams.size() && cam < x_offset.size(); ++cam) {
    const Eigen::Vector2f offset(static_cast<float>(x_offset[cam]), 0);
    for (const Keypoint& kp : observations.cams[cam]) {
      const auto it = cam < history_.size() ? history_[cam].find(kp.id) : decltype(history_[cam].end()){};
      const bool has_trail = cam < history_.size() && it != history_[cam].end() && it->second.size() > 1;
      if (has_trail) {
        for (std::size_t i = 1; i < it->second.size(); ++i)
          canvas.line(it->second[i - 1] + offset, it->second[i] + offset, kTrail);
      }
      const Rgb& colour = !has_trail ? kNew : (cam > 0 && in_cam0.count(kp.id) ? kStereo : kTracked);
      canvas.marker(kp.px + offset, colour);
    }
  }
  io::write_png_rgb(path, width, height, canvas.rgb);
}

}  // namespace vkvio::app
