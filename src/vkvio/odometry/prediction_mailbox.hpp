// SPDX-License-Identifier: BSD-3-Clause
// The prediction mailbox (threaded mode): IMU-predicted keypoint positions handed from the backend
// thread to the frontend thread. The backend posts, after each frame, a prediction for the oldest
// frame the frontend has not started; a frontend that finds none for its frame asks an idle
// backend, which answers at once. The mailbox also keeps the times of the queued frames (the
// targets).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>

#include "vkvio/core/observations.hpp"

namespace vkvio::odometry {

class PredictionMailbox {
 public:
  /// Producer: a frame at `t_ns` joins the frontend's queue.
  void frame_queued(int64_t t_ns);
  /// Backend: the oldest queued frame, which the next prediction is for; none when none is queued.
  [[nodiscard]] std::optional<int64_t> next_target() const;
  /// Backend: the prediction for the frame at `target_t_ns`.
  void post(int64_t target_t_ns, KeypointsPerCamera keypoints);
  /// Backend: the answer to a request for `t_ns`; `keypoints` without any point: none to make.
  void answer(int64_t t_ns, KeypointsPerCamera keypoints);
  /// Frontend, starting the frame at `t_ns`: takes it off the queued times, then (when `wanted`)
  /// returns the prediction for it. Without one, `ask(t_ns)` may post a request to the backend
  /// (true: posted), whose answer is waited for; none when the answer has no point either.
  std::optional<KeypointsPerCamera> take(int64_t t_ns, bool wanted, const std::function<bool(int64_t)>& ask);

 private:
  mutable std::mutex mutex_;
  std::condition_variable answered_;
  int64_t target_t_ns_ = -1;  ///< the frame prediction_ is for; -1 = none
  KeypointsPerCamera prediction_;
  int64_t answered_t_ns_ = -1;  ///< newest request the backend answered
  std::deque<int64_t> queued_frame_times_ns_;
};

}  // namespace vkvio::odometry
