// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/nonoverlap_cells.hpp"

#include <algorithm>

namespace vkvio::frontend {

bool is_masked(const FrontendConfig& config, std::size_t cam, const Eigen::Vector2f& px) {
  if (cam >= config.masks.size()) return false;
  const auto& rects = config.masks[cam];
  return std::any_of(rects.begin(), rects.end(), [&](const MaskRect& m) { return m.contains(px.x(), px.y()); });
}

const std::vector<uint8_t>& NonOverlapCells::cells(std::size_t cam, double depth_m, const RigGeometry& rig,
                                                   const std::vector<CellGrid>& grids,
                                                   const Eigen::Vector2i& cam0_size) {
  if (depth_m != depth_m_ || cells_.size() != rig.num_cameras()) {
    cells_.assign(rig.num_cameras(), {});
    for (std::size_t i = 1; i < rig.num_cameras(); ++i) {
      cells_[i] = rig.cells_seen_by_cam0(i, grids[i], depth_m, cam0_size.x(), cam0_size.y());
    }
    depth_m_ = depth_m;
  }
  return cells_[cam];
}

}  // namespace vkvio::frontend
