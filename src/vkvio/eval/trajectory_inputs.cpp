// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/trajectory_inputs.hpp"

#include <string>
#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

std::filesystem::path first_existing(const std::filesystem::path& path, const std::vector<const char*>& candidates,
                                     const char* role) {
  if (!std::filesystem::exists(path)) throw make_error("{}: {} not found", path.string(), role);
  if (!std::filesystem::is_directory(path)) return path;
  std::string tried;
  for (const char* c : candidates) {
    if (std::filesystem::is_regular_file(path / c)) return path / c;
    tried += tried.empty() ? c : std::string(", ") + c;
  }
  throw make_error("{}: folder holds no {} (looked for {})", path.string(), role, tried);
}

}  // namespace

std::filesystem::path find_estimate_file(const std::filesystem::path& path) {
  return first_existing(path, {"trajectory.csv"}, "estimated trajectory");
}

std::filesystem::path find_ground_truth_file(const std::filesystem::path& path) {
  return first_existing(
      path,
      {"mav0/state_groundtruth_estimate0/data.csv", "mav0/gt/data.csv", "mav0/mocap0/data.csv", "groundtruth.csv"},
      "ground truth");
}

}  // namespace vkvio::eval
