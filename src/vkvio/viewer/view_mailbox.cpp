// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/view_mailbox.hpp"

#include <algorithm>

namespace vkvio::viewer {

void ViewMailbox::push_image(int64_t t_ns, const Image16& cam0) {
  if (!images_wanted_.load(std::memory_order_relaxed) || cam0.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_image_copy_ < min_image_period_) return;
  last_image_copy_ = now;
  Image16 copy = cam0;  // outside the lock: the viewer's thread never waits for a copy
  std::lock_guard lock(mutex_);
  if (images_ahead_.size() >= kImagesAhead) images_ahead_.pop_front();
  images_ahead_.emplace_back(t_ns, std::move(copy));
}

void ViewMailbox::push_result(const odometry::FrameResult& result) {
  odometry::FrameResult light = result;
  std::vector<Eigen::Vector3d> landmarks;
  if (light.pose) landmarks.swap(light.pose->landmarks_world);
  std::lock_guard lock(mutex_);
  if (pending_.size() >= max_pending_) {
    pending_.erase(pending_.begin());
    ++dropped_;
  }
  pending_.push_back(std::move(light));
  if (result.pose) {  // a newer snapshot of the window simply replaces the older one
    heavy_.landmarks_world = std::move(landmarks);
    heavy_.landmarks_t_ns = result.t_ns;
  }
  // Images of frames older than this result will find no result any more.
  while (!images_ahead_.empty() && images_ahead_.front().first < result.t_ns) images_ahead_.pop_front();
  if (!images_ahead_.empty() && images_ahead_.front().first == result.t_ns) {
    // An image the viewer did not get to is replaced: latest-wins, not counted (nobody may watch).
    heavy_.image = std::move(images_ahead_.front().second);
    heavy_.image_t_ns = result.t_ns;
    images_ahead_.pop_front();
  }
}

ViewMailbox::Taken ViewMailbox::take() {
  Taken taken;
  std::lock_guard lock(mutex_);
  taken.results.swap(pending_);
  taken.landmarks_world.swap(heavy_.landmarks_world);
  taken.landmarks_t_ns = std::exchange(heavy_.landmarks_t_ns, -1);
  taken.image = std::exchange(heavy_.image, std::nullopt);
  taken.image_t_ns = std::exchange(heavy_.image_t_ns, -1);
  return taken;
}

std::size_t ViewMailbox::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace vkvio::viewer
