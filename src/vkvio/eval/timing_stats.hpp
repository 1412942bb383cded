// SPDX-License-Identifier: BSD-3-Clause
// Summary statistics of per-frame times, with the definitions the paper's tables use.
#pragma once

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>

namespace vkvio::eval {

/// Statistics of a set of durations (any unit; VkVIO passes milliseconds).
/// std is the population standard deviation (divide by n), as numpy.std; median and p99 interpolate
/// linearly between the two closest ranks, as numpy.percentile's default. Non-finite values (a stage
/// that did not run) are left out; with no values left, count is 0 and every field is 0.
struct TimingStats {
  std::size_t count = 0;
  double mean = 0.0;
  double std = 0.0;
  double median = 0.0;
  double p99 = 0.0;
  double min = 0.0;
  double max = 0.0;

  [[nodiscard]] static TimingStats from(std::span<const double> values);
};

/// The q-th percentile (q in [0, 100]) of `values` with linear interpolation; 0 when empty.
[[nodiscard]] double percentile(std::span<const double> values, double q);

/// {"count", "mean", "std", "median", "p99", "min", "max"}; count 0 writes nulls for the rest.
[[nodiscard]] nlohmann::json to_json(const TimingStats& stats);
/// Reads what to_json wrote; `where` names the file and key for errors.
[[nodiscard]] TimingStats timing_stats_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace vkvio::eval
