// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/keyframe_policy.hpp"

#include <gtest/gtest.h>

namespace vkvio::backend {
namespace {

TEST(KeyframePolicy, NeedsLowConnectedRatioAndEnoughFrames) {
  EXPECT_TRUE(should_take_keyframe(60, 40, 6, 0.7, 5));   // 0.6 < 0.7, 6 > 5
  EXPECT_FALSE(should_take_keyframe(60, 40, 5, 0.7, 5));  // "> 5" is strict
  EXPECT_FALSE(should_take_keyframe(70, 30, 9, 0.7, 5));  // 0.7 is not < 0.7
  EXPECT_FALSE(should_take_keyframe(0, 0, 9, 0.7, 5));    // nothing tracked: ratio undefined
}

KeyframeMarginalizationInput eight_keyframes() {
  KeyframeMarginalizationInput in;
  for (int64_t k = 1; k <= 8; ++k) {
    in.kf_ids.insert(k);
    in.removable.insert(k);
    in.positions[k] = Eigen::Vector3d(static_cast<double>(k), 0, 0);
    in.num_points_kf[k] = 100;
    in.num_points_connected[k] = 50;
  }
  in.max_kfs = 7;
  return in;
}

TEST(KeyframePolicy, PrefersOldestWeaklyConnectedKeyframe) {
  KeyframeMarginalizationInput in = eight_keyframes();
  in.num_points_connected[3] = 5;  // 5 % < 10 %
  in.num_points_connected[5] = 0;
  EXPECT_EQ(select_keyframes_to_marginalize(in), std::set<int64_t>{3});
}

TEST(KeyframePolicy, NeverPicksTheNewestTwo) {
  KeyframeMarginalizationInput in = eight_keyframes();
  in.num_points_connected[7] = 0;
  in.num_points_connected[8] = 0;
  const std::set<int64_t> chosen = select_keyframes_to_marginalize(in);
  ASSERT_EQ(chosen.size(), 1u);
  EXPECT_LT(*chosen.begin(), 7);
}

TEST(KeyframePolicy, DsoScoreDropsTheCandidateNearestTheNewestKeyframe) {
  // Each candidate's own term 1/(0 + 1e-5) dominates the sum, so the score
  // is ≈ 1e5·sqrt(distance to the newest keyframe): keyframe 2, moved next to keyframe 8, goes.
  KeyframeMarginalizationInput in = eight_keyframes();
  in.positions[2] = Eigen::Vector3d(7.5, 0.2, 0);
  EXPECT_EQ(select_keyframes_to_marginalize(in), std::set<int64_t>{2});
}

TEST(KeyframePolicy, RemovesUntilMaxKfsRemain) {
  KeyframeMarginalizationInput in = eight_keyframes();
  in.max_kfs = 5;
  EXPECT_EQ(select_keyframes_to_marginalize(in).size(), 3u);
}

}  // namespace
}  // namespace vkvio::backend
