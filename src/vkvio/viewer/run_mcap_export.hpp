// SPDX-License-Identifier: BSD-3-Clause
// `vkvio run --export mcap FILE`: a run's results as a ROS 2 MCAP recording that Foxglove Studio
// and `ros2 bag play` open (channels: docs/mcap_export.md). Written through McapWriter, i.e. a
// hidden temporary renamed into place by finish(): an interrupted export leaves no file.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/mcap_writer.hpp"
#include "vkvio/odometry/odometry.hpp"
#include "vkvio/viewer/track_image.hpp"

namespace vkvio::viewer {

struct RunExportOptions {
  io::mcap::Compression compression = io::mcap::Compression::Zstd;
  /// nav_msgs/Path (the whole trajectory so far) is written at most this often in sensor time,
  /// and once after the last frame: one per frame would grow the file with the square of its length.
  int64_t path_period_ns = 1'000'000'000;
  int jpeg_quality = 80;
};

class RunMcapExporter {
 public:
  RunMcapExporter(const std::filesystem::path& out, const camera::Calibration& calib, RunExportOptions options = {});
  /// One result, in frame order; `cam0` is its camera-0 image (nullptr: no image message).
  void add(const odometry::FrameResult& result, const Image16* cam0);
  /// The last Path, the summary; renames the file into place.
  void finish();
  [[nodiscard]] uint64_t message_count() const { return writer_.message_count(); }

 private:
  uint16_t channel(std::string_view topic, std::string_view type);

  io::McapWriter writer_;
  const camera::Calibration& calib_;
  RunExportOptions options_;
  uint16_t odometry_ = 0, tf_ = 0, tf_static_ = 0, path_ = 0, landmarks_ = 0, image_ = 0;
  uint16_t frontend_ms_ = 0, backend_ms_ = 0, end_to_end_ms_ = 0;
  std::vector<std::pair<int64_t, SE3d>> poses_;
  int64_t last_path_t_ns_ = INT64_MIN;
  bool static_written_ = false;
  TrackImage tracks_;
};

/// Adds every result of a run, each with its camera-0 image read again from `dataset` (after the
/// run, so that the export costs the run nothing), and finishes the file.
void export_run(RunMcapExporter& exporter, const std::vector<odometry::FrameResult>& results,
                const io::DatasetReader& dataset);

}  // namespace vkvio::viewer
