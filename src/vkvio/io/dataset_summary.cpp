// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_summary.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "vkvio/core/time.hpp"

namespace vkvio::io {

StreamStats stream_stats(const std::vector<int64_t>& t_ns) {
  StreamStats stats;
  stats.count = t_ns.size();
  if (t_ns.empty()) return stats;
  stats.first_t_ns = t_ns.front();
  stats.last_t_ns = t_ns.back();
  if (t_ns.size() < 2) return stats;
  stats.rate_hz = static_cast<double>(t_ns.size() - 1) / ns_to_s(stats.span_ns());
  std::vector<int64_t> intervals(t_ns.size() - 1);
  for (std::size_t i = 0; i + 1 < t_ns.size(); ++i) intervals[i] = t_ns[i + 1] - t_ns[i];
  std::vector<int64_t> sorted = intervals;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  stats.median_interval_ns = sorted[sorted.size() / 2];
  const double gap_threshold_ns = StreamStats::kGapFactor * static_cast<double>(stats.median_interval_ns);
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (static_cast<double>(intervals[i]) <= gap_threshold_ns) continue;
    ++stats.num_gaps;
    if (intervals[i] > stats.largest_gap_ns) {
      stats.largest_gap_ns = intervals[i];
      stats.largest_gap_start_t_ns = t_ns[i];
    }
  }
  return stats;
}

DatasetSummary summarize_dataset(const DatasetReader& reader) {
  DatasetSummary summary;
  summary.info = reader.info();
  summary.frames = stream_stats(reader.frame_timestamps_ns());
  std::vector<int64_t> t_ns;
  t_ns.reserve(reader.imu().size());
  for (const ImuSample& sample : reader.imu()) t_ns.push_back(sample.t_ns);
  summary.imu = stream_stats(t_ns);
  t_ns.clear();
  for (const GroundTruthPose& pose : reader.ground_truth()) t_ns.push_back(pose.t_ns);
  summary.ground_truth = stream_stats(t_ns);
  return summary;
}

namespace {

/// Seconds relative to the first frame, signed: "+1.050 s".
std::string relative_s(int64_t t_ns, int64_t origin_ns) { return fmt::format("{:+.3f} s", ns_to_s(t_ns - origin_ns)); }

std::string gaps_line(const StreamStats& stats, int64_t origin_ns) {
  if (stats.num_gaps == 0) {
    return fmt::format("none (no interval > {} x median {:.3f} ms)", StreamStats::kGapFactor,
                       stats.median_interval_ns * 1e-6);
  }
  return fmt::format("{} interval{} > {} x median {:.3f} ms; largest {:.3f} ms at {}", stats.num_gaps,
                     stats.num_gaps == 1 ? "" : "s", StreamStats::kGapFactor, stats.median_interval_ns * 1e-6,
                     stats.largest_gap_ns * 1e-6, relative_s(stats.largest_gap_start_t_ns, origin_ns));
}

}  // namespace

std::string format_dataset_summary(const DatasetSummary& summary) {
  const DatasetInfo& info = summary.info;
  const StreamStats& frames = summary.frames;
  const int64_t origin_ns = frames.first_t_ns;
  std::string out;
  const auto line = [&out](const std::string& key, const std::string& value) {
    // Bag topics name cameras and may be longer than the key column.
    out += fmt::format("{:<14}{}{}\n", key, key.size() >= 14 ? " " : "", value);
  };
  line("dataset", info.root.string());
  line("format", std::string(dataset_format_name(info.format)));
  line("cameras", fmt::format("{}", info.num_cameras));
  for (std::size_t cam = 0; cam < info.num_cameras; ++cam) {
    line(fmt::format("  {}", info.camera_names.at(cam)),
         fmt::format("{}x{}", info.resolution.at(cam).x(), info.resolution.at(cam).y()));
  }
  line("frames", fmt::format("{} ({})", frames.count, info.frame_list_path.string()));
  line("  rate",
       fmt::format("{:.3f} Hz (median interval {:.3f} ms)", frames.rate_hz, frames.median_interval_ns * 1e-6));
  line("  span", fmt::format("{} .. {} ns", frames.first_t_ns, frames.last_t_ns));
  line("  duration", fmt::format("{:.3f} s", ns_to_s(frames.span_ns())));
  line("  gaps", gaps_line(frames, origin_ns));
  line("  dropped",
       info.num_dropped_frames == 0
           ? std::string("0")
           : fmt::format("{} listed frame{} skipped: an image is missing (first: {})", info.num_dropped_frames,
                         info.num_dropped_frames == 1 ? "" : "s", info.first_dropped_image.string()));
  const StreamStats& imu = summary.imu;
  if (imu.count == 0) {
    line("imu", "none");
  } else {
    line("imu", fmt::format("{} samples ({})", imu.count, info.imu_path.string()));
    line("  rate", fmt::format("{:.3f} Hz (median interval {:.3f} ms)", imu.rate_hz, imu.median_interval_ns * 1e-6));
    line("  span", fmt::format("{:.3f} s, from {} to {} of the first frame", ns_to_s(imu.span_ns()),
                               relative_s(imu.first_t_ns, origin_ns), relative_s(imu.last_t_ns, origin_ns)));
    line("  gaps", gaps_line(imu, origin_ns));
  }
  const StreamStats& gt = summary.ground_truth;
  if (gt.count == 0) {
    line("ground truth", "none");
  } else {
    line("ground truth", fmt::format("{} poses, {} columns ({})", gt.count, info.ground_truth_columns,
                                     info.ground_truth_path.string()));
    line("  rate", fmt::format("{:.3f} Hz", gt.rate_hz));
    line("  span", fmt::format("{:.3f} s, from {} to {} of the first frame", ns_to_s(gt.span_ns()),
                               relative_s(gt.first_t_ns, origin_ns), relative_s(gt.last_t_ns, origin_ns)));
    line("  gaps", gaps_line(gt, origin_ns));
  }
  for (const std::string& note : info.notes) line("note", note);
  return out;
}

}  // namespace vkvio::io
