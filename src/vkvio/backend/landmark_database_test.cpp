// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/landmark_database.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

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

TEST(LandmarkDatabase, RemovingFramesFromAWindowOfLandmarksGivesTheSameAtAnyThreadCount) {
  // Many landmarks, so that the erasure runs as several parallel tasks: the survivors and their
  // observations follow from each landmark's own frames alone.
  const auto make = [] {
    LandmarkDatabase<float> db;
    for (int id = 0; id < 600; ++id) {
      const int64_t host = 10 * (id % 7);
      Landmark<float> lm = landmark_seen_in(host, {{host, 0}});
      for (int k = 1; k <= id % 5; ++k) lm.obs[{host + 10 * k, k % 2}] = Eigen::Vector2f(float(k), float(id));
      db.add(static_cast<KeypointId>(id), lm);
    }
    return db;
  };
  std::size_t expected_size = 0;
  std::size_t expected_obs = 0;
  for (int id = 0; id < 600; ++id) {
    const int64_t host = 10 * (id % 7);
    if (host == 20) continue;               // hosted in a removed keyframe
    std::size_t kept = host == 30 ? 0 : 1;  // the host's own observation goes with frame 30
    for (int k = 1; k <= id % 5; ++k) kept += host + 10 * k == 20 || host + 10 * k == 30 ? 0 : 1;
    if (kept < LandmarkDatabase<float>::kMinNumObs) continue;
    ++expected_size;
    expected_obs += kept;
  }
  for (const int threads : {1, 3}) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    LandmarkDatabase<float> db = make();
    arena.execute([&] { db.remove_frames({20, 30}, {20}); });
    EXPECT_EQ(db.size(), expected_size) << threads << " threads";
    EXPECT_EQ(db.num_observations(), expected_obs) << threads << " threads";
    for (const auto& [id, lm] : db.landmarks()) {
      EXPECT_EQ(lm.obs.count({20, 0}) + lm.obs.count({20, 1}) + lm.obs.count({30, 0}) + lm.obs.count({30, 1}), 0u);
      EXPECT_NE(lm.host.t_ns, 20);
    }
  }
}

}  // namespace
}  // namespace vkvio::backend
