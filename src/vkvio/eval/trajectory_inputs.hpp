// SPDX-License-Identifier: BSD-3-Clause
// Finding the trajectory file a user means when they name a folder.
#pragma once

#include <filesystem>

namespace vkvio::eval {

/// A file is taken as is. A folder is searched for the estimate: DIR/trajectory.csv (a `vkvio run`
/// directory). Throws vkvio::Error listing what was tried.
[[nodiscard]] std::filesystem::path find_estimate_file(const std::filesystem::path& path);

/// A file is taken as is. A folder is searched, in Basalt's order, for a EuRoC/ASL ground truth:
/// mav0/state_groundtruth_estimate0/data.csv, mav0/gt/data.csv, mav0/mocap0/data.csv; then for
/// DIR/groundtruth.csv (a `vkvio run` directory). Throws vkvio::Error listing what was tried.
[[nodiscard]] std::filesystem::path find_ground_truth_file(const std::filesystem::path& path);

}  // namespace vkvio::eval
