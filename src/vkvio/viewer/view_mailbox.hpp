// SPDX-License-Identifier: BSD-3-Clause
// Where a run hands its frames to the live viewer without ever waiting for it. The run's thread
// pushes each result (and camera 0's image, only while someone watches it) and goes on; the
// viewer's thread takes what came since its last look. The small per-frame part (pose, timing,
// keypoints) is kept for every frame up to a bound, so the trajectory and the plots have no
// gaps; the expensive part (landmarks, the image to draw and encode) is latest-wins: a frame
// that the viewer did not get to before the next one is dropped, counted, and costs the run
// nothing more than a copy.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

#include "vkvio/core/image.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::viewer {

class ViewMailbox {
 public:
  /// At most this many results wait for the viewer (oldest dropped beyond it).
  explicit ViewMailbox(std::size_t max_pending_results = 4096) : max_pending_(max_pending_results) {}

  /// Viewer's thread: whether camera 0's images are wanted (someone subscribed to them).
  void set_images_wanted(bool wanted) { images_wanted_.store(wanted, std::memory_order_relaxed); }
  /// An image is copied at most this often (wall clock); the frames between get none.
  void set_min_image_period(std::chrono::nanoseconds period) { min_image_period_ = period; }

  /// Run's thread, before the frame enters the pipeline: keeps a copy of the image while wanted.
  void push_image(int64_t t_ns, const Image16& cam0);
  /// Run's thread, each result in frame order.
  void push_result(const odometry::FrameResult& result);

  struct Taken {
    /// Every result since the last take, without landmarks (keypoints kept for the track trails).
    std::vector<odometry::FrameResult> results;
    /// The newest result's landmarks (world frame) and its time; empty when it had none.
    std::vector<Eigen::Vector3d> landmarks_world;
    int64_t landmarks_t_ns = -1;
    /// Camera 0's image of the newest result that had one (drawn with the tracks so far).
    std::optional<Image16> image;
    int64_t image_t_ns = -1;
  };
  /// Viewer's thread.
  Taken take();
  /// Results dropped over the bound (replaced images and landmarks are latest-wins, not counted).
  [[nodiscard]] std::size_t dropped() const;

 private:
  static constexpr std::size_t kImagesAhead = 16;  ///< images waiting for their result (pipeline depth)

  std::size_t max_pending_;
  std::atomic<bool> images_wanted_{false};
  std::chrono::nanoseconds min_image_period_{0};
  std::chrono::steady_clock::time_point last_image_copy_{};  ///< run's thread only
  mutable std::mutex mutex_;
  std::vector<odometry::FrameResult> pending_;
  std::deque<std::pair<int64_t, Image16>> images_ahead_;
  Taken heavy_;  // landmarks and image only
  std::size_t dropped_ = 0;
};

}  // namespace vkvio::viewer
