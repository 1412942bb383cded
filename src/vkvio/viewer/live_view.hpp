// SPDX-License-Identifier: BSD-3-Clause
// `vkvio run --view` and `vkvio view RUN_DIR`: a run's results shown live on the viewer's web page
// and to Foxglove Studio (docs/viewer.md). The run pushes into a ViewMailbox and never waits; the
// server's thread turns what it finds there into ROS 2 messages (ros2_run_messages.hpp), only
// for channels someone subscribed to, and drops what it cannot keep up with.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/pipeline/run_session.hpp"
#include "vkvio/viewer/foxglove_server.hpp"
#include "vkvio/viewer/track_image.hpp"
#include "vkvio/viewer/view_mailbox.hpp"

namespace vkvio::viewer {

/// Default port of `--view` (the Foxglove bridges' usual one).
inline constexpr uint16_t kDefaultViewPort = 8765;

struct LiveViewOptions {
  TransportOptions transport;
  int jpeg_quality = 75;
  /// Camera 0's image is copied, drawn and encoded at most this often (wall clock): it is the
  /// costly message (about 4 ms of JPEG encoding for 752x480 on the viewer's thread).
  std::chrono::milliseconds image_period{200};
  /// The whole path at most this often, and once whenever the results pause (the run's end).
  std::chrono::milliseconds path_period{1000};
  /// At most this many ground-truth poses are sent (a 200 Hz ground truth is thinned).
  std::size_t max_ground_truth_poses = 4000;
};

/// The folder of the web page: $VKVIO_WEB_DIR, else <prefix>/share/vkvio/web/viewer for an
/// installed app, else web/viewer of the source tree this was built from.
[[nodiscard]] std::string default_web_root();

/// The channels LiveView serves (topic, ROS 2 type), in channel-id order from 1.
[[nodiscard]] const std::vector<std::pair<std::string, std::string>>& live_view_topics();

class LiveView {
 public:
  /// `calib` for the camera frames (tf_static; may have no cameras); `ground_truth` in its own
  /// world frame (empty: none), shown aligned to the estimate at the first pose.
  LiveView(camera::Calibration calib, std::vector<io::GroundTruthPose> ground_truth, LiveViewOptions options);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  /// Listens; throws vkvio::Error naming the port when it cannot (in use, bad address).
  void start();
  /// Sends what is left and closes the connections.
  void stop();
  [[nodiscard]] uint16_t port() const { return server_.port(); }
  /// The page's address, "http://127.0.0.1:8765/".
  [[nodiscard]] std::string url() const;

  /// The run's thread; never waits for the viewer.
  void push_frame(const FrameSet& frames);
  void push_result(const odometry::FrameResult& result);
  /// Adds push_frame/push_result to a run's callbacks (keeping the callbacks already there).
  void attach(pipeline::RunCallbacks& callbacks);
  /// Keeps serving (the final state, to pages opened late) for `duration` or until `stop` is set.
  void linger(std::chrono::duration<double> duration, const std::atomic<bool>* stop) const;

  /// View frames (landmarks, images) and messages the viewer dropped rather than slow the run.
  [[nodiscard]] uint64_t dropped() const { return mailbox_.dropped() + server_.dropped_messages(); }

 private:
  void tick(FoxgloveServer& server);
  void publish_result(FoxgloveServer& server, const odometry::FrameResult& result);
  void publish_image(FoxgloveServer& server, int64_t t_ns, const Image16& cam0);
  void publish_ground_truth(FoxgloveServer& server, int64_t t_ns, const SE3d& T_world_imu);

  camera::Calibration calib_;
  std::vector<io::GroundTruthPose> ground_truth_;
  LiveViewOptions options_;
  ViewMailbox mailbox_;
  // The server's thread's state:
  TrackImage tracks_;
  std::vector<std::pair<int64_t, SE3d>> poses_;
  std::size_t poses_in_last_path_ = 0;
  bool static_sent_ = false;
  bool ground_truth_sent_ = false;
  std::chrono::steady_clock::time_point last_path_sent_{};
  std::chrono::steady_clock::time_point last_image_sent_{};
  std::chrono::steady_clock::time_point last_result_at_{};
  std::optional<std::pair<int64_t, Image16>> unsent_image_;  ///< the newest image not sent, for the pause
  FoxgloveServer server_;                                    // last: its thread uses the members above
};

}  // namespace vkvio::viewer
