// SPDX-License-Identifier: BSD-3-Clause
// A ROS 1 or ROS 2 bag as a dataset. Opening makes one streaming pass over the bag (one chunk or
// message in memory at a time) that keeps where each image message lies, its stamp and the IMU
// samples; frames are decoded from the bag on demand. Cameras are paired into frame sets by stamp.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vkvio/io/bag_options.hpp"
#include "vkvio/io/bag_source.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

/// A path that names a bag: a `.bag` file, a ROS 2 bag folder (metadata.yaml) or one of its `.db3`
/// files, or an `.mcap` file (alone or in a rosbag2 folder).
bool is_bag_path(const std::filesystem::path& path);

class BagDatasetReader final : public DatasetReader {
 public:
  /// Throws vkvio::Error naming the bag for: no IMU topic, several IMU topics without --topics, no
  /// image topic, a given topic that is not in the bag (listing those that are), an image
  /// encoding not handled, or no frame set in which every camera has an image.
  BagDatasetReader(std::unique_ptr<BagSource> source, DatasetFormat format, BagOptions options);

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const std::vector<int64_t>& frame_timestamps_ns() const override { return frame_t_ns_; }
  [[nodiscard]] FrameSet load_frame(std::size_t index) const override;
  [[nodiscard]] const std::vector<ImuSample>& imu() const override { return imu_; }
  [[nodiscard]] const std::vector<GroundTruthPose>& ground_truth() const override { return ground_truth_; }

  /// The image topics, one per camera, and the IMU topic.
  [[nodiscard]] const std::vector<std::string>& image_topics() const { return info_.camera_names; }
  [[nodiscard]] const std::string& imu_topic() const { return imu_topic_; }
  /// Per camera: images that joined no frame set (no partner within the tolerance, or a repeated stamp).
  [[nodiscard]] const std::vector<std::size_t>& unmatched_images() const { return unmatched_; }
  /// Empty when the bag was read to its end; else where it stopped.
  [[nodiscard]] const std::string& stopped_reason() const { return stopped_reason_; }

 private:
  struct ImageEntry {
    int64_t t_ns = 0;
    BagMessageRef ref;
  };
  struct Camera {
    std::size_t topic = 0;
    RosMessageKind kind = RosMessageKind::Image;
    std::vector<ImageEntry> images;
  };

  void pair_cameras();
  [[nodiscard]] Image16 decode(std::size_t cam, const ImageEntry& entry) const;
  void warn(const std::string& message) const;

  std::unique_ptr<BagSource> source_;
  BagOptions options_;
  DatasetInfo info_;
  std::string imu_topic_;
  std::vector<Camera> cameras_;
  std::vector<int64_t> frame_t_ns_;
  std::vector<std::vector<ImageEntry>> frame_images_;  ///< per frame, per camera
  std::vector<std::size_t> unmatched_;
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthPose> ground_truth_;
  std::string stopped_reason_;
};

/// Opens `path` (see is_bag_path) as a bag dataset.
std::unique_ptr<DatasetReader> open_bag(const std::filesystem::path& path, const BagOptions& options = {});

}  // namespace vkvio::io
