// SPDX-License-Identifier: BSD-3-Clause
// The frame's average depth: the harmonic mean of the observing cameras' distances, worked out by
// hand on two landmarks ahead of a camera that stepped back, and the same bits for any thread
// count on a window of many landmarks.
#include "vkvio/backend/average_depth.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <random>

namespace vkvio::backend {
namespace {

constexpr int64_t kHostNs = 100;
constexpr int64_t kFrameNs = 200;

/// Host frame at the origin; the observing frame 1 m behind it along the optical axis (z); two
/// cameras, both at the IMU.
SlidingWindow<float> two_frame_window() {
  SlidingWindow<float> window;
  window.T_i_c = {SE3<float>(), SE3<float>()};
  window.frame_poses[kHostNs].T_lin = SE3<float>();
  window.frame_poses[kFrameNs].T_lin = SE3<float>(Eigen::Quaternionf::Identity(), Eigen::Vector3f(0.0f, 0.0f, -1.0f));
  return window;
}

void add_landmark(SlidingWindow<float>& window, KeypointId id, const Eigen::Vector2f& u, float inverse_distance) {
  Landmark<float> lm;
  lm.host = {kHostNs, 0};
  lm.u = u;
  lm.inverse_distance = inverse_distance;
  lm.obs[lm.host] = Eigen::Vector2f::Zero();
  window.landmarks.add(id, std::move(lm));
}

TEST(AverageDepth, IsTheHarmonicMeanOfTheObservingCamerasDistances) {
  SlidingWindow<float> window = two_frame_window();
  add_landmark(window, 1, Eigen::Vector2f::Zero(), 0.5f);   // on the axis, 2 m from the host: 3 m from the frame
  add_landmark(window, 2, Eigen::Vector2f::Zero(), 0.25f);  // 4 m from the host: 5 m
  FrameObservations frame;
  frame.t_ns = kFrameNs;
  frame.cams.resize(2);
  frame.cams[0] = {Keypoint{1, {0, 0}, 0}, Keypoint{2, {0, 0}, 0}, Keypoint{9, {0, 0}, 0}};  // 9: no landmark
  frame.cams[1] = {Keypoint{2, {0, 0}, 0}};
  // 3 observations with landmarks at 3, 5 and 5 m: 3 / (1/3 + 2/5) = 45/11 m.
  EXPECT_NEAR(harmonic_average_depth_m(window, frame, 7.0), 45.0 / 11.0, 1e-5);

  FrameObservations unseen = frame;
  unseen.cams = {{Keypoint{9, {0, 0}, 0}}, {}};
  EXPECT_EQ(harmonic_average_depth_m(window, unseen, 7.0), 7.0) << "no landmark observed: the fallback";
}

TEST(AverageDepth, IsTheSameBitsForOneAndFourThreads) {
  SlidingWindow<float> window = two_frame_window();
  FrameObservations frame;
  frame.t_ns = kFrameNs;
  frame.cams.resize(2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> bearing(-0.4f, 0.4f);
  std::uniform_real_distribution<float> inverse_distance(0.05f, 1.0f);
  for (KeypointId id = 1; id <= 700; ++id) {
    add_landmark(window, id, Eigen::Vector2f(bearing(rng), bearing(rng)), inverse_distance(rng));
    frame.cams[id % 3 == 0 ? 1 : 0].push_back(Keypoint{id, {0, 0}, 0});
  }
  const auto depth_with = [&](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    double depth = 0;
    arena.execute([&] { depth = harmonic_average_depth_m(window, frame, 7.0); });
    return depth;
  };
  const double serial = depth_with(1);
  EXPECT_GT(serial, 1.0);
  EXPECT_LT(serial, 21.0);
  EXPECT_EQ(depth_with(4), serial);
}

}  // namespace
}  // namespace vkvio::backend
