// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/live_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "vkvio/core/install_paths.hpp"
#include "vkvio/io/jpeg_encode.hpp"
#include "vkvio/viewer/ros2_run_messages.hpp"

#ifndef VKVIO_REPO_WEB_DIR
#error "VKVIO_REPO_WEB_DIR must be defined by src/vkvio/viewer/module.cmake"
#endif

namespace vkvio::viewer {
namespace {

enum Channel : uint32_t {
  kOdometry = 1,
  kTf,
  kTfStatic,
  kPath,
  kGroundTruth,
  kLandmarks,
  kImage,
  kFrontendMs,
  kBackendMs,
  kEndToEndMs,
};

uint64_t stamp(int64_t t_ns) { return t_ns < 0 ? 0 : static_cast<uint64_t>(t_ns); }

/// No result for this long: the run has ended or stalls; what is held back goes out. Longer than
/// a frame interval of a live run, so a 20 Hz run does not get the whole path every frame.
constexpr std::chrono::milliseconds kPause{300};

/// The ground-truth sample nearest `t_ns`, when one is within 50 ms.
const io::GroundTruthPose* nearest(const std::vector<io::GroundTruthPose>& gt, int64_t t_ns) {
  const auto after = std::lower_bound(gt.begin(), gt.end(), t_ns, [](const auto& p, int64_t t) { return p.t_ns < t; });
  const io::GroundTruthPose* best = nullptr;
  if (after != gt.end()) best = &*after;
  if (after != gt.begin() && (best == nullptr || t_ns - std::prev(after)->t_ns < best->t_ns - t_ns)) {
    best = &*std::prev(after);
  }
  constexpr int64_t kMaxGapNs = 50'000'000;
  return best != nullptr && std::abs(best->t_ns - t_ns) <= kMaxGapNs ? best : nullptr;
}

}  // namespace

std::string default_web_root() {
  if (const char* env = std::getenv("VKVIO_WEB_DIR"); env != nullptr && *env != '\0') return env;
  if (const auto installed = installed_share_dir("web/viewer")) return installed->string();
  return VKVIO_REPO_WEB_DIR;
}

const std::vector<std::pair<std::string, std::string>>& live_view_topics() {
  // In the order of Channel above.
  static const std::vector<std::pair<std::string, std::string>> topics = {
      {"/vkvio/odometry", "nav_msgs/msg/Odometry"},
      {"/tf", "tf2_msgs/msg/TFMessage"},
      {"/tf_static", "tf2_msgs/msg/TFMessage"},
      {"/vkvio/path", "nav_msgs/msg/Path"},
      {"/vkvio/ground_truth", "nav_msgs/msg/Path"},
      {"/vkvio/landmarks", "sensor_msgs/msg/PointCloud2"},
      {"/vkvio/cam0/tracks/compressed", "sensor_msgs/msg/CompressedImage"},
      {"/vkvio/timing/frontend_ms", "std_msgs/msg/Float64"},
      {"/vkvio/timing/backend_ms", "std_msgs/msg/Float64"},
      {"/vkvio/timing/end_to_end_ms", "std_msgs/msg/Float64"},
  };
  return topics;
}

LiveView::LiveView(camera::Calibration calib, std::vector<io::GroundTruthPose> ground_truth, LiveViewOptions options)
    : calib_(std::move(calib)),
      ground_truth_(std::move(ground_truth)),
      options_(std::move(options)),
      server_(ros2_channels(live_view_topics()), options_.transport, "vkvio-run",
              [this](FoxgloveServer& server) { tick(server); }) {
  // Images are copied (about 0.1 ms for 752x480, at most every image_period) also while nobody
  // watches, so that a page opened after the run shows the last one; only drawing and encoding
  // wait for a subscriber.
  mailbox_.set_images_wanted(true);
  mailbox_.set_min_image_period(options_.image_period);
}

LiveView::~LiveView() { stop(); }

void LiveView::start() { server_.start(); }

void LiveView::stop() { server_.stop(); }

std::string LiveView::url() const {
  const std::string& host = options_.transport.host;
  const bool any = host == "0.0.0.0" || host == "::";
  return fmt::format("http://{}:{}/", any ? "localhost" : host, port());
}

void LiveView::push_frame(const FrameSet& frames) {
  if (!frames.images.empty()) mailbox_.push_image(frames.t_ns, frames.images.front());
}

void LiveView::push_result(const odometry::FrameResult& result) { mailbox_.push_result(result); }

void LiveView::attach(pipeline::RunCallbacks& callbacks) {
  callbacks.on_frame = [this, before = std::move(callbacks.on_frame)](const FrameSet& frames) {
    push_frame(frames);
    if (before) before(frames);
  };
  callbacks.on_result = [this, before = std::move(callbacks.on_result)](const odometry::FrameResult& r) {
    push_result(r);
    if (before) before(r);
  };
}

void LiveView::linger(std::chrono::duration<double> duration, const std::atomic<bool>* stop) const {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(duration);
  while (std::chrono::steady_clock::now() < until && (stop == nullptr || !stop->load())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void LiveView::tick(FoxgloveServer& server) {
  ViewMailbox::Taken taken = mailbox_.take();
  const auto now = std::chrono::steady_clock::now();
  // Drawn and encoded while someone watches, at most every image_period; and once when the
  // results pause (the run's end), so that a page opened later still shows the last image.
  const bool image_due = now - last_image_sent_ >= options_.image_period && server.has_subscribers(kImage);
  for (const odometry::FrameResult& r : taken.results) {
    tracks_.update(r.cam0_keypoints);
    publish_result(server, r);
    if (taken.image && r.t_ns == taken.image_t_ns) {
      if (image_due) {
        publish_image(server, r.t_ns, *taken.image);
        last_image_sent_ = now;
      } else {
        unsent_image_.emplace(r.t_ns, std::move(*taken.image));
      }
    }
  }
  if (!taken.results.empty()) last_result_at_ = now;
  const bool paused = now - last_result_at_ >= kPause;
  if (paused && unsent_image_) {
    // With the newest tracks: those of the image's own frame unless a result without an image
    // (dropped by the mailbox's rate) came after it; a tiny difference for the last look.
    publish_image(server, unsent_image_->first, unsent_image_->second);
    unsent_image_.reset();
  }
  if (taken.landmarks_t_ns >= 0) {
    server.publish(kLandmarks, stamp(taken.landmarks_t_ns),
                   point_cloud_message(taken.landmarks_t_ns, taken.landmarks_world));
  }
  // The path when it is due, and when the results pause (the run's end) so the last one is whole.
  const bool path_due = now - last_path_sent_ >= options_.path_period || paused;
  if (path_due && poses_.size() != poses_in_last_path_) {
    server.publish(kPath, stamp(poses_.back().first), path_message(poses_.back().first, poses_));
    poses_in_last_path_ = poses_.size();
    last_path_sent_ = now;
  }
}

void LiveView::publish_image(FoxgloveServer& server, int64_t t_ns, const Image16& cam0) {
  const RgbImage drawn = tracks_.draw(cam0);
  const std::vector<uint8_t> jpeg = io::encode_jpeg_rgb(drawn.width, drawn.height, drawn.rgb, options_.jpeg_quality);
  server.publish(kImage, stamp(t_ns), compressed_image_message(t_ns, "cam0", "jpeg", jpeg));
}

void LiveView::publish_result(FoxgloveServer& server, const odometry::FrameResult& r) {
  const uint64_t t = stamp(r.t_ns);
  if (!static_sent_) {
    std::vector<NamedTransform> cameras;
    for (std::size_t cam = 0; cam < calib_.T_imu_cam.size(); ++cam) {
      cameras.push_back({std::string(kBodyFrame), fmt::format("cam{}", cam), calib_.T_imu_cam[cam]});
    }
    server.publish(kTfStatic, t, tf_message(r.t_ns, cameras));
    static_sent_ = true;
  }
  if (r.pose) {
    poses_.emplace_back(r.t_ns, r.pose->T_world_imu);
    if (!ground_truth_sent_) publish_ground_truth(server, r.t_ns, r.pose->T_world_imu);
    if (server.has_subscribers(kOdometry)) server.publish(kOdometry, t, odometry_message(*r.pose));
    if (server.has_subscribers(kTf)) {
      server.publish(kTf, t,
                     tf_message(r.t_ns, {{std::string(kWorldFrame), std::string(kBodyFrame), r.pose->T_world_imu}}));
    }
  }
  const std::pair<uint32_t, double> timings[] = {
      {kFrontendMs, r.frontend_times.total_ms}, {kBackendMs, r.backend_ms}, {kEndToEndMs, r.end_to_end_ms}};
  for (const auto& [channel, ms] : timings) {
    if (server.has_subscribers(channel)) server.publish(channel, t, float64_message(ms));
  }
}

void LiveView::publish_ground_truth(FoxgloveServer& server, int64_t t_ns, const SE3d& T_world_imu) {
  ground_truth_sent_ = true;  // tried once: at the first pose
  const io::GroundTruthPose* at_start = nearest(ground_truth_, t_ns);
  if (at_start == nullptr) return;
  // Both worlds have z against gravity; one rigid transform at the start is enough to look at
  // (the run directory's ATE uses a least-squares SE(3) alignment instead).
  const SE3d T_est_gt = T_world_imu * at_start->T_world_imu.inverse();
  const std::size_t step = std::max<std::size_t>(1, ground_truth_.size() / options_.max_ground_truth_poses + 1);
  std::vector<std::pair<int64_t, SE3d>> aligned;
  for (std::size_t i = 0; i < ground_truth_.size(); i += step) {
    aligned.emplace_back(ground_truth_[i].t_ns, T_est_gt * ground_truth_[i].T_world_imu);
  }
  server.publish(kGroundTruth, stamp(t_ns), path_message(t_ns, aligned));
}

}  // namespace vkvio::viewer
