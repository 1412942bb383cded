// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::io {

/// Body (IMU) pose in the world from the dataset's ground truth.
struct GroundTruthPose {
  int64_t t_ns = 0;
  SE3d T_world_imu;
};

enum class DatasetFormat { Auto, Euroc, TumVi, Msd, KittiRaw, KittiOdometry };

/// What `vkvio info` prints: everything known without decoding every image.
struct DatasetInfo {
  DatasetFormat format = DatasetFormat::Auto;
  std::filesystem::path root;
  std::size_t num_cameras = 0;
  std::vector<Eigen::Vector2i> resolution;  ///< per camera, from the first frame's images
  std::size_t num_frames = 0;
};

/// A dataset on disk. Frames are decoded on demand (never the whole sequence in memory);
/// IMU and ground truth are small and held whole. Every error names the file and the line or field.
class DatasetReader {
 public:
  virtual ~DatasetReader() = default;
  [[nodiscard]] virtual const DatasetInfo& info() const = 0;
  /// Frame times, strictly increasing.
  [[nodiscard]] virtual const std::vector<int64_t>& frame_timestamps_ns() const = 0;
  /// Decodes frame `index` of every camera to uint16 (8-bit << 8). Throws vkvio::Error naming the file.
  [[nodiscard]] virtual FrameSet load_frame(std::size_t index) const = 0;
  /// Raw IMU samples in time order; empty when the dataset has no IMU.
  [[nodiscard]] virtual const std::vector<ImuSample>& imu() const = 0;
  /// Ground-truth body poses in time order; empty when there is none.
  [[nodiscard]] virtual const std::vector<GroundTruthPose>& ground_truth() const = 0;
};

/// Opens a dataset, detecting the layout when `format` is Auto.
std::unique_ptr<DatasetReader> open_dataset(const std::filesystem::path& root,
                                            DatasetFormat format = DatasetFormat::Auto);

}  // namespace vkvio::io
