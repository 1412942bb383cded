// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/duplicate_tracks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace vkvio::frontend {
namespace {

Keypoint at(KeypointId id, float x, float y) { return Keypoint{id, Eigen::Vector2f(x, y), 10.0f}; }

// The rule as its header states it, point against every kept point: what the bucketed
// implementation must reproduce exactly.
std::vector<uint8_t> all_pairs_reference(const std::vector<Keypoint>& points, const std::vector<Keypoint>& cam0,
                                         float radius_px) {
  std::vector<uint8_t> duplicate(points.size(), 0);
  if (!(radius_px > 0)) return duplicate;
  std::vector<std::size_t> order;
  for (int paired = 1; paired >= 0; --paired) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const bool in_cam0 =
          std::any_of(cam0.begin(), cam0.end(), [&](const Keypoint& k) { return k.id == points[i].id; });
      if (in_cam0 == (paired == 1)) order.push_back(i);
    }
  }
  std::vector<std::size_t> kept;
  for (const std::size_t i : order) {
    for (const std::size_t k : kept) {
      if ((points[k].px - points[i].px).squaredNorm() < radius_px * radius_px) duplicate[i] = 1;
    }
    if (duplicate[i] == 0) kept.push_back(i);
  }
  return duplicate;
}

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

TEST(DuplicateTracks, SameAsAllPairsOnClustersOfThousandsOfPoints) {
  // Clusters of points closer than the radius (many duplicates, chains of near points), some on
  // steps just under the radius, a NaN and an infinite one, for several radii: over a 2880x2160
  // image (cells wider than the radius) and packed into 40x30 px (cells of the radius itself).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-1.5f, 1.5f);
  for (const Eigen::Vector2f& extent_px : {Eigen::Vector2f(2880, 2160), Eigen::Vector2f(40, 30)}) {
    std::uniform_real_distribution<float> image_x(-3.0f, extent_px.x()), image_y(-3.0f, extent_px.y());
    for (const float radius_px : {0.5f, 1.0f, 2.5f}) {
      std::vector<Keypoint> cam1, cam0;
      for (KeypointId id = 0; cam1.size() < 3000; ++id) {
        const float cx = image_x(rng), cy = image_y(rng);
        for (int k = 0; k < 3; ++k) {
          cam1.push_back(at(3 * id + k, cx + radius_px * jitter(rng), cy + radius_px * jitter(rng)));
        }
        if (id % 3 == 0) cam0.push_back(at(3 * id + 2, cx, cy));  // the youngest of the cluster has a partner
      }
      for (int k = 0; k < 6; ++k) cam1.push_back(at(100000 + k, 10.0f + radius_px * static_cast<float>(k) * 0.999f, 7));
      cam1.push_back(at(200000, std::numeric_limits<float>::quiet_NaN(), 5));
      cam1.push_back(at(200001, std::numeric_limits<float>::infinity(), 5));
      const std::vector<uint8_t> expected = all_pairs_reference(cam1, cam0, radius_px);
      ASSERT_GT(std::count(expected.begin(), expected.end(), 1), 300) << "the case must hold many duplicates";
      EXPECT_EQ(duplicate_tracks(cam1, cam0, radius_px), expected)
          << "radius " << radius_px << ", extent " << extent_px.transpose();
    }
  }
}

TEST(DuplicateTracks, PointsFarApartOfATinyRadiusStayDistinct) {
  // A grid of radius-sized cells over this spread would not fit in memory: the cells grow, the result does not change.
  const std::vector<Keypoint> cam0;
  const std::vector<Keypoint> cam1{at(1, -1e30f, 0), at(2, 0, 0), at(3, 1e-4f, 0), at(4, 1e30f, 1e30f)};
  EXPECT_EQ(duplicate_tracks(cam1, cam0, 1e-3f), (std::vector<uint8_t>{0, 0, 1, 0}));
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
