// SPDX-License-Identifier: BSD-3-Clause
// KITTI stereo sequences: raw drives (image_00/, image_01/, each with data/*.png and timestamps.txt
// in local clock time) and the odometry benchmark (image_0/, image_1/, times.txt in seconds).
// Grey stereo only; no IMU and no ground truth.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

class KittiDatasetReader final : public DatasetReader {
 public:
  /// `format` is KittiRaw (root holds image_00/, image_01/) or KittiOdometry (root is
  /// sequences/NN holding image_0/, image_1/, times.txt).
  KittiDatasetReader(const std::filesystem::path& root, DatasetFormat format);

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const std::vector<int64_t>& frame_timestamps_ns() const override { return frame_t_ns_; }
  [[nodiscard]] FrameSet load_frame(std::size_t index) const override;
  [[nodiscard]] const std::vector<ImuSample>& imu() const override { return no_imu_; }
  [[nodiscard]] const std::vector<GroundTruthPose>& ground_truth() const override { return no_ground_truth_; }
  [[nodiscard]] std::filesystem::path image_path(std::size_t index, std::size_t camera) const override;

 private:
  DatasetInfo info_;
  std::vector<std::filesystem::path> image_dirs_;
  std::vector<int64_t> frame_t_ns_;
  std::vector<std::string> filenames_;
  std::vector<ImuSample> no_imu_;
  std::vector<GroundTruthPose> no_ground_truth_;
};

/// Parses a KITTI raw timestamp "YYYY-MM-DD hh:mm:ss.fffffffff" as if it were UTC, in ns since
/// 1970 (the clock is local; only differences matter). Returns false when the text does not match.
bool parse_kitti_clock_time(std::string_view text, int64_t& t_ns_out);

}  // namespace vkvio::io
