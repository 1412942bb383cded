// SPDX-License-Identifier: BSD-3-Clause
// The detection grid shared by both frontends, so that cells, and hence keypoint ids,
// are the same on CPU and GPU.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace vkvio::frontend {

/// Basalt's grid geometry: ⌊w/C⌋ × ⌊h/C⌋ cells of C×C starting at ((w mod C)/2, (h mod C)/2);
/// the margin strips around them are never searched. Cells are indexed column-major
/// (index = column · rows + row), the order in which new ids are given.
struct CellGrid {
  int cell_px = 0;
  int x_start = 0;
  int y_start = 0;
  int cols = 0;
  int rows = 0;

  [[nodiscard]] int num_cells() const { return cols * rows; }
  /// Cell holding pixel `px`, or −1 outside the searched area.
  [[nodiscard]] int cell_of(const Eigen::Vector2f& px) const;
  [[nodiscard]] int cell_x(int cell) const { return x_start + (cell / rows) * cell_px; }
  [[nodiscard]] int cell_y(int cell) const { return y_start + (cell % rows) * cell_px; }
};

CellGrid make_cell_grid(int width, int height, int cell_px);

/// The FAST thresholds Basalt tries: max, max/2, … while ≥ min (40, 20, 10, 5 by default).
std::vector<int> fast_threshold_sequence(int max_threshold, int min_threshold);

}  // namespace vkvio::frontend
