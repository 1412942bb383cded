// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/rig_geometry.hpp"

namespace vkvio::frontend {

/// True when `px` of camera `cam` lies in one of that camera's mask rectangles.
[[nodiscard]] bool is_masked(const FrontendConfig& config, std::size_t cam, const Eigen::Vector2f& px);

/// Per camera ≥ 1, the cells cam0 sees at the current depth guess, recomputed
/// only when the depth guess changes: both frontends detect in the other cells only.
class NonOverlapCells {
 public:
  const std::vector<uint8_t>& cells(std::size_t cam, double depth_m, const RigGeometry& rig,
                                    const std::vector<CellGrid>& grids, const Eigen::Vector2i& cam0_size);

 private:
  std::vector<std::vector<uint8_t>> cells_;  ///< per camera, for depth_m_
  double depth_m_ = -1;
};

}  // namespace vkvio::frontend
