// SPDX-License-Identifier: BSD-3-Clause
// The statistics `vkvio info` prints about a dataset: counts, rates, spans and gaps of the frame,
// IMU and ground-truth streams. Computed from timestamps only (no image is decoded).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

/// Timing of one stream of strictly increasing timestamps.
struct StreamStats {
  std::size_t count = 0;
  int64_t first_t_ns = 0;
  int64_t last_t_ns = 0;
  double rate_hz = 0.0;  ///< (count − 1) / span; 0 with fewer than 2 samples
  int64_t median_interval_ns = 0;
  /// Intervals longer than kGapFactor × the median: their number, the longest and where it starts.
  std::size_t num_gaps = 0;
  int64_t largest_gap_ns = 0;
  int64_t largest_gap_start_t_ns = 0;

  static constexpr double kGapFactor = 2.5;
  [[nodiscard]] int64_t span_ns() const { return last_t_ns - first_t_ns; }
};

StreamStats stream_stats(const std::vector<int64_t>& t_ns);

struct DatasetSummary {
  DatasetInfo info;
  StreamStats frames;
  StreamStats imu;           ///< count 0 when there is no IMU
  StreamStats ground_truth;  ///< count 0 when there is no ground truth
};

DatasetSummary summarize_dataset(const DatasetReader& reader);

/// The multi-line human-readable report of `vkvio info`.
std::string format_dataset_summary(const DatasetSummary& summary);

}  // namespace vkvio::io
