// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/duplicate_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace vkvio::frontend {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// The kept points bucketed in square cells at least radius_px wide: a point strictly within the
// radius of a kept one lies in the same cell or one of the eight around it, so each point is tested
// against the few kept points near it, not against all of them. The all-pairs scan this replaces
// was quadratic: at 2x2880x2160 a camera holds ~4000 points and it cost ~10 ms of host time a frame.
// The test itself is the same float expression as before, so the result is bit for bit the same.
class KeptPointGrid {
 public:
  KeptPointGrid(const std::vector<Keypoint>& points, float radius_px)
      : points_(&points), radius2_px2_(radius_px * radius_px), cell_of_(points.size(), kNone), next_(points.size()) {
    Eigen::Vector2d min_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
    Eigen::Vector2d max_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::lowest());
    for (const Keypoint& p : points) {
      if (!p.px.allFinite()) continue;  // never near anything (every comparison with it is false)
      min_px = min_px.cwiseMin(p.px.cast<double>());
      max_px = max_px.cwiseMax(p.px.cast<double>());
    }
    if (min_px.x() > max_px.x()) return;  // no finite point
    // 1 % wider than the radius: float rounding in the distance test can never reach past the
    // neighbouring cells. Wider still where the points spread over too many cells for the memory.
    double cell_px = 1.01 * static_cast<double>(radius_px);
    const double max_cells = std::max<double>(1024.0, 4.0 * static_cast<double>(points.size()));
    const Eigen::Vector2d extent_px = max_px - min_px;
    while ((std::floor(extent_px.x() / cell_px) + 1) * (std::floor(extent_px.y() / cell_px) + 1) > max_cells) {
      cell_px *= 2;
    }
    cols_ = static_cast<std::size_t>(std::floor(extent_px.x() / cell_px)) + 1;
    rows_ = static_cast<std::size_t>(std::floor(extent_px.y() / cell_px)) + 1;
    head_.assign(cols_ * rows_, kNone);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].px.allFinite()) continue;
      const Eigen::Vector2d cell = (points[i].px.cast<double>() - min_px) / cell_px;
      const std::size_t col = std::min(cols_ - 1, static_cast<std::size_t>(cell.x()));
      const std::size_t row = std::min(rows_ - 1, static_cast<std::size_t>(cell.y()));
      cell_of_[i] = row * cols_ + col;
    }
  }

  /// Whether point i lies strictly within the radius of a point kept so far.
  [[nodiscard]] bool near_kept(std::size_t i) const {
    if (cell_of_[i] == kNone) return false;
    const std::size_t col = cell_of_[i] % cols_, row = cell_of_[i] / cols_;
    const std::vector<Keypoint>& points = *points_;
    for (std::size_t r = row > 0 ? row - 1 : 0; r <= std::min(rows_ - 1, row + 1); ++r) {
      for (std::size_t c = col > 0 ? col - 1 : 0; c <= std::min(cols_ - 1, col + 1); ++c) {
        for (std::size_t k = head_[r * cols_ + c]; k != kNone; k = next_[k]) {
          if ((points[k].px - points[i].px).squaredNorm() < radius2_px2_) return true;
        }
      }
    }
    return false;
  }

  void keep(std::size_t i) {
    if (cell_of_[i] == kNone) return;
    next_[i] = head_[cell_of_[i]];
    head_[cell_of_[i]] = i;
  }

 private:
  const std::vector<Keypoint>* points_;
  float radius2_px2_;
  std::size_t cols_ = 0, rows_ = 0;
  std::vector<std::size_t> cell_of_;  ///< per point, its cell (kNone: not finite)
  std::vector<std::size_t> head_;     ///< per cell, the last kept point in it (a list through next_)
  std::vector<std::size_t> next_;
};

}  // namespace

std::vector<uint8_t> duplicate_tracks(const std::vector<Keypoint>& points, const std::vector<Keypoint>& cam0,
                                      float radius_px) {
  std::vector<uint8_t> duplicate(points.size(), 0);
  if (!(radius_px > 0) || points.size() < 2) return duplicate;
  // Both lists ascend in id: one merge walk finds the partners.
  std::vector<uint8_t> paired(points.size(), 0);
  for (std::size_t i = 0, j = 0; i < points.size(); ++i) {
    while (j < cam0.size() && cam0[j].id < points[i].id) ++j;
    paired[i] = j < cam0.size() && cam0[j].id == points[i].id;
  }
  // Rank order: paired first, then by id (points are in ascending id already, so a stable
  // partition keeps that order inside each group).
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_partition(order.begin(), order.end(), [&](std::size_t i) { return paired[i] != 0; });
  // Greedy: each point against the points kept before it.
  KeptPointGrid kept(points, radius_px);
  for (const std::size_t i : order) {
    if (kept.near_kept(i)) {
      duplicate[i] = 1;
    } else {
      kept.keep(i);
    }
  }
  return duplicate;
}

void erase_duplicate_tracks(std::vector<Keypoint>& points, const std::vector<Keypoint>& cam0, float radius_px) {
  const std::vector<uint8_t> duplicate = duplicate_tracks(points, cam0, radius_px);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (duplicate[i] == 0) points[kept++] = points[i];
  }
  points.resize(kept);
}

}  // namespace vkvio::frontend
