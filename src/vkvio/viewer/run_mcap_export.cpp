// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/run_mcap_export.hpp"

#include <fmt/format.h>

#include <map>
#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/io/jpeg_encode.hpp"
#include "vkvio/io/ros2_schemas.hpp"
#include "vkvio/viewer/ros2_run_messages.hpp"

namespace vkvio::viewer {

RunMcapExporter::RunMcapExporter(const std::filesystem::path& out, const camera::Calibration& calib,
                                 RunExportOptions options)
    : writer_(out, {options.compression, std::size_t{4} << 20, "ros2"}), calib_(calib), options_(options) {
  odometry_ = channel("/vkvio/odometry", "nav_msgs/msg/Odometry");
  tf_ = channel("/tf", "tf2_msgs/msg/TFMessage");
  tf_static_ = channel("/tf_static", "tf2_msgs/msg/TFMessage");
  path_ = channel("/vkvio/path", "nav_msgs/msg/Path");
  landmarks_ = channel("/vkvio/landmarks", "sensor_msgs/msg/PointCloud2");
  image_ = channel("/vkvio/cam0/tracks/compressed", "sensor_msgs/msg/CompressedImage");
  frontend_ms_ = channel("/vkvio/timing/frontend_ms", "std_msgs/msg/Float64");
  backend_ms_ = channel("/vkvio/timing/backend_ms", "std_msgs/msg/Float64");
  end_to_end_ms_ = channel("/vkvio/timing/end_to_end_ms", "std_msgs/msg/Float64");
}

uint16_t RunMcapExporter::channel(std::string_view topic, std::string_view type) {
  // A schema per channel: MCAP allows sharing, but the file is no smaller for it in practice.
  const uint16_t schema = writer_.add_schema(type, "ros2msg", io::ros2msg_schema(type));
  return writer_.add_channel(topic, "cdr", schema);
}

void RunMcapExporter::add(const odometry::FrameResult& result, const Image16* cam0) {
  if (result.t_ns < 0) return;  // MCAP times are unsigned; a dataset's times are not negative
  const auto t = static_cast<uint64_t>(result.t_ns);
  if (!static_written_) {
    std::vector<NamedTransform> cameras;
    for (std::size_t cam = 0; cam < calib_.num_cameras(); ++cam) {
      cameras.push_back({std::string(kBodyFrame), fmt::format("cam{}", cam), calib_.T_imu_cam[cam]});
    }
    writer_.write(tf_static_, t, t, tf_message(result.t_ns, cameras));
    static_written_ = true;
  }
  tracks_.update(result.cam0_keypoints);
  if (result.pose) {
    const backend::PoseEstimate& pose = *result.pose;
    writer_.write(odometry_, t, t, odometry_message(pose));
    writer_.write(tf_, t, t,
                  tf_message(result.t_ns, {{std::string(kWorldFrame), std::string(kBodyFrame), pose.T_world_imu}}));
    writer_.write(landmarks_, t, t, point_cloud_message(result.t_ns, pose.landmarks_world));
    poses_.emplace_back(result.t_ns, pose.T_world_imu);
    if (last_path_t_ns_ == INT64_MIN || result.t_ns - last_path_t_ns_ >= options_.path_period_ns) {
      writer_.write(path_, t, t, path_message(result.t_ns, poses_));
      last_path_t_ns_ = result.t_ns;
    }
  }
  if (cam0 != nullptr && !cam0->empty()) {
    const RgbImage drawn = tracks_.draw(*cam0);
    const std::vector<uint8_t> jpeg = io::encode_jpeg_rgb(drawn.width, drawn.height, drawn.rgb, options_.jpeg_quality);
    writer_.write(image_, t, t, compressed_image_message(result.t_ns, "cam0", "jpeg", jpeg));
  }
  writer_.write(frontend_ms_, t, t, float64_message(result.frontend_times.total_ms));
  writer_.write(backend_ms_, t, t, float64_message(result.backend_ms));
  writer_.write(end_to_end_ms_, t, t, float64_message(result.end_to_end_ms));
}

void RunMcapExporter::finish() {
  if (!poses_.empty() && last_path_t_ns_ != poses_.back().first) {
    const auto t = static_cast<uint64_t>(poses_.back().first);
    writer_.write(path_, t, t, path_message(poses_.back().first, poses_));
  }
  writer_.finish();
}

void export_run(RunMcapExporter& exporter, const std::vector<odometry::FrameResult>& results,
                const io::DatasetReader& dataset) {
  for (const odometry::FrameResult& r : results) {
    std::optional<Image16> cam0;
    if (r.frame_index < dataset.info().num_frames) {
      try {
        FrameSet frames = dataset.load_frame(r.frame_index);
        if (!frames.images.empty()) cam0 = std::move(frames.images.front());
      } catch (const Error&) {
        // The run dropped this frame for its image already (and said so); it gets no image message.
      }
    }
    exporter.add(r, cam0 ? &*cam0 : nullptr);
  }
  exporter.finish();
}

}  // namespace vkvio::viewer
