// SPDX-License-Identifier: BSD-3-Clause
// The prediction mailbox (threaded mode): IMU-predicted keypoint positions handed from the backend
// thread to the frontend thread. The backend posts, after each frame, a prediction for the oldest
// frame the frontend has not started (frames count from their announcement, which comes before
// the producer waits for room in the pipeline, so the next frame is known by then); a frontend
// that finds none for its frame asks an idle backend, which answers at once. With
// wait_for_prediction the frontend first waits until the frames before its own are published.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>

#include "vkvio/core/observations.hpp"

namespace vkvio::odometry {

class PredictionMailbox {
 public:
  /// Producer: a frame at `t_ns` is coming to the frontend.
  void frame_queued(int64_t t_ns);
  /// Backend: the oldest queued frame, which the next prediction is for; none when none is queued.
  [[nodiscard]] std::optional<int64_t> next_target() const;
  /// Backend: the prediction for the frame at `target_t_ns`.
  void post(int64_t target_t_ns, KeypointsPerCamera keypoints);
  /// Backend: the answer to a request for `t_ns`; `keypoints` without any point: none to make.
  void answer(int64_t t_ns, KeypointsPerCamera keypoints);
  /// Backend: one more frame's result is out (results come out in frame order).
  void frame_published();
  /// Frontend: waits until `count` frames are published; false once closed.
  bool wait_published(std::size_t count);
  /// The pipeline stops: every wait returns.
  void close();
  /// Frontend, starting the frame at `t_ns`: takes it off the queued times, then (when `wanted`)
  /// returns the prediction for it. Without one, `ask(t_ns)` may post a request to the backend
  /// (true: posted), whose answer is waited for, at most 50 ms unless `patient` (then until it
  /// comes or the mailbox closes); none when the answer has no point either.
  std::optional<KeypointsPerCamera> take(int64_t t_ns, bool wanted, const std::function<bool(int64_t)>& ask,
                                         bool patient = false);

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int64_t target_t_ns_ = -1;  ///< the frame prediction_ is for; -1 = none
  KeypointsPerCamera prediction_;
  int64_t answered_t_ns_ = -1;  ///< newest request the backend answered
  std::deque<int64_t> queued_frame_times_ns_;
  std::size_t published_ = 0;
  bool closed_ = false;
};

}  // namespace vkvio::odometry
