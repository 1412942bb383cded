// SPDX-License-Identifier: BSD-3-Clause
// The ASL ("EuRoC") layout, shared by EuRoC, TUM-VI (16-bit images, mocap0 ground truth) and the
// Monado SLAM datasets (cam0..camN-1, gt/ ground truth). Spec D.1/D.2.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

/// Reads mav0/camK/data.csv-style sequences with any number of cameras.
class AslDatasetReader final : public DatasetReader {
 public:
  /// `root` is the sequence folder that holds mav0/, or mav0/ itself. `format` (Euroc, TumVi or
  /// Msd) only labels the data: the three are read the same way.
  AslDatasetReader(const std::filesystem::path& root, DatasetFormat format);

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const std::vector<int64_t>& frame_timestamps_ns() const override { return frame_t_ns_; }
  [[nodiscard]] FrameSet load_frame(std::size_t index) const override;
  [[nodiscard]] const std::vector<ImuSample>& imu() const override { return imu_; }
  [[nodiscard]] const std::vector<GroundTruthPose>& ground_truth() const override { return ground_truth_; }
  [[nodiscard]] std::filesystem::path image_path(std::size_t index, std::size_t camera) const override;

 private:
  void read_frame_list();
  void read_imu();
  void read_ground_truth();

  std::filesystem::path mav0_;
  DatasetInfo info_;
  std::vector<std::filesystem::path> image_dirs_;  ///< mav0/camK/data per camera
  std::vector<int64_t> frame_t_ns_;
  std::vector<std::string> filenames_;  ///< cam0's file name, used for every camera
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthPose> ground_truth_;
};

/// The mav0 folder of an ASL sequence (`root/mav0` or `root` itself), or empty when `root` is not one.
std::filesystem::path find_mav0(const std::filesystem::path& root);

/// Tells EuRoC, TUM-VI and MSD apart by layout: state_groundtruth_estimate0/ → Euroc (whatever the
/// camera count); else gt/ or more than two cameras → Msd; else mocap0/ → TumVi; else Euroc.
DatasetFormat detect_asl_flavour(const std::filesystem::path& mav0);

}  // namespace vkvio::io
