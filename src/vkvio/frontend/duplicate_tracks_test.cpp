// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/duplicate_tracks.hpp"

#include <gtest/gtest.h>

namespace vkvio::frontend {
namespace {

Keypoint at(KeypointId id, float x, float y) { return Keypoint{id, Eigen::Vector2f(x, y), 10.0f}; }

TEST(DuplicateTracks, TheTrackWithoutCam0PartnerGivesWayToTheNewStereoPair) {
  // Track 3 lost its cam0 track; cam0 re-detected the corner as 9, matched 0.3 px from 3.
  const std::vector<Keypoint> cam0{at(1, 10, 10), at(9, 50.2f, 40)};
  const std::vector<Keypoint> cam1{at(1, 8, 10), at(3, 48.0f, 40), at(9, 48.3f, 40)};
  EXPECT_EQ(duplicate_tracks(cam1, cam0, 1.0f), (std::vector<uint8_t>{0, 1, 0}));
}

TEST(DuplicateTracks, AmongTracksWithoutPartnerTheOlderStays) {
  const std::vector<Keypoint> cam0;
  const std::vector<Keypoint> cam1{at(4, 20, 20), at(7, 20.5f, 20.5f), at(8, 30, 30)};
  EXPECT_EQ(duplicate_tracks(cam1, cam0, 1.0f), (std::vector<uint8_t>{0, 1, 0}));
}

TEST(DuplicateTracks, OnlyPointsStrictlyInsideTheRadiusAndNothingWhenOff) {
  const std::vector<Keypoint> cam0;
  const std::vector<Keypoint> cam1{at(1, 0, 0), at(2, 1.0f, 0), at(3, 1.99f, 0)};
  // 2 is exactly 1 px from 1: kept; 3 is 0.99 px from the kept 2: dropped.
  EXPECT_EQ(duplicate_tracks(cam1, cam0, 1.0f), (std::vector<uint8_t>{0, 0, 1}));
  EXPECT_EQ(duplicate_tracks(cam1, cam0, 0.0f), (std::vector<uint8_t>{0, 0, 0}));
}

TEST(DuplicateTracks, ADroppedPointDoesNotSuppressItsNeighbours) {
  // 2 falls to 1; 3 is near 2 only, not near 1: it stays (greedy against the kept points).
  const std::vector<Keypoint> cam0;
  const std::vector<Keypoint> cam1{at(1, 0, 0), at(2, 0.8f, 0), at(3, 1.6f, 0)};
  EXPECT_EQ(duplicate_tracks(cam1, cam0, 1.0f), (std::vector<uint8_t>{0, 1, 0}));
}

TEST(DuplicateTracks, EraseRemovesTheMarkedPointsInOrder) {
  const std::vector<Keypoint> cam0{at(1, 10, 10), at(9, 50.2f, 40)};
  std::vector<Keypoint> cam1{at(1, 8, 10), at(3, 48.0f, 40), at(9, 48.3f, 40)};
  erase_duplicate_tracks(cam1, cam0, 1.0f);
  ASSERT_EQ(cam1.size(), 2u);
  EXPECT_EQ(cam1[0].id, 1u);
  EXPECT_EQ(cam1[1].id, 9u);
}

}  // namespace
}  // namespace vkvio::frontend
