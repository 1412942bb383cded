// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/se3.hpp"
#include "vkvio/io/bag_options.hpp"

namespace vkvio::io {

/// Body (IMU) pose in the world from the dataset's ground truth.
struct GroundTruthPose {
  int64_t t_ns = 0;
  SE3d T_world_imu;
};

enum class DatasetFormat { Auto, Euroc, TumVi, Msd, KittiRaw, KittiOdometry, Ros1Bag, Ros2Bag };

/// "auto", "euroc", "tumvi", "msd", "kitti-raw", "kitti-odometry", "ros1-bag", "ros2-bag".
std::string_view dataset_format_name(DatasetFormat format);
/// Inverse of dataset_format_name; throws vkvio::Error listing the accepted names.
DatasetFormat dataset_format_from_name(std::string_view name);

/// What `vkvio info` prints: everything known without decoding every image.
struct DatasetInfo {
  DatasetFormat format = DatasetFormat::Auto;
  std::filesystem::path root;
  std::size_t num_cameras = 0;
  std::vector<Eigen::Vector2i> resolution;  ///< per camera, from the first frame's images
  std::size_t num_frames = 0;
  std::vector<std::string> camera_names;  ///< per camera: "cam0", "image_00", …
  /// Frames listed by the dataset but skipped because an image is missing in at least one camera
  /// (Basalt skips such frames too); `first_dropped_image` names the first missing file.
  std::size_t num_dropped_frames = 0;
  std::filesystem::path first_dropped_image;
  std::filesystem::path frame_list_path;    ///< cam0/data.csv, image_00/timestamps.txt, times.txt
  std::filesystem::path imu_path;           ///< empty when the dataset has no IMU
  std::filesystem::path ground_truth_path;  ///< empty when there is no ground truth
  std::size_t ground_truth_columns = 0;     ///< 8 (t, p, q) or 17+ (… v, b_w, b_a)
  /// Further lines for `vkvio info` (a bag's unmatched images, where reading a damaged bag stopped).
  std::vector<std::string> notes;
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
  /// The image file of `camera` at frame `index` (for error messages and checks); empty when unknown.
  [[nodiscard]] virtual std::filesystem::path image_path(std::size_t /*index*/, std::size_t /*camera*/) const {
    return {};
  }
};

/// Opens a dataset, detecting the layout when `format` is Auto: `mav0/` (or the mav0 folder itself)
/// → EuRoC/ASL (without state_groundtruth_estimate0: MSD when it has gt/ or more than 2 cameras,
/// TUM-VI when it has mocap0; all three use the same reader), `image_00/` → KITTI raw, `image_0/` +
/// `times.txt` → KITTI odometry; a `.bag` file → ROS 1 bag, a folder with metadata.yaml (or one of
/// its `.db3` files) → ROS 2 bag, read with `bag_options`. Throws vkvio::Error naming the folder
/// and what was looked for.
std::unique_ptr<DatasetReader> open_dataset(const std::filesystem::path& root,
                                            DatasetFormat format = DatasetFormat::Auto,
                                            const BagOptions& bag_options = {});

}  // namespace vkvio::io
