// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/landmark_database.hpp"

#include <gtest/gtest.h>

namespace vkvio::backend {
namespace {

Landmark<float> landmark_seen_in(int64_t host_t_ns, std::initializer_list<FrameCamId> where) {
  Landmark<float> lm;
  lm.host = {host_t_ns, 0};
  for (const FrameCamId& w : where) lm.obs[w] = Eigen::Vector2f(float(w.t_ns), float(w.cam));
  return lm;
}

TEST(LandmarkDatabase, RemovingFramesDropsTheirObservationsHostedLandmarksAndTooSparseOnes) {
  LandmarkDatabase<float> db;
  db.add(1, landmark_seen_in(10, {{10, 0}, {10, 1}, {20, 0}, {20, 1}, {30, 0}}));  // keeps 10 and 30
  db.add(2, landmark_seen_in(20, {{20, 0}, {30, 1}}));                             // host removed
  db.add(3, landmark_seen_in(10, {{10, 0}, {20, 0}, {20, 1}}));                    // one left: dropped
  db.add(4, landmark_seen_in(30, {{30, 0}, {30, 1}, {40, 0}}));                    // untouched
  db.remove_frames({20, 25}, {20});

  ASSERT_TRUE(db.contains(1));
  const Landmark<float>& one = db.at(1);
  ASSERT_EQ(one.obs.size(), 3u);
  EXPECT_EQ(one.obs.begin()->first, (FrameCamId{10, 0}));
  EXPECT_EQ(std::next(one.obs.begin())->first, (FrameCamId{10, 1}));
  EXPECT_EQ(one.obs.rbegin()->first, (FrameCamId{30, 0}));
  EXPECT_EQ(one.obs.rbegin()->second, Eigen::Vector2f(30.f, 0.f));
  EXPECT_FALSE(db.contains(2));
  EXPECT_FALSE(db.contains(3));
  ASSERT_TRUE(db.contains(4));
  EXPECT_EQ(db.at(4).obs.size(), 3u);
  EXPECT_EQ(db.size(), 2u);
  EXPECT_EQ(db.num_observations(), 6u);
}

}  // namespace
}  // namespace vkvio::backend
