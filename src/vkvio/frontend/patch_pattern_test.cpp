// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/patch_pattern.hpp"

#include <gtest/gtest.h>

namespace vkvio::frontend {
namespace {

TEST(PatchPattern, Pattern52IsTheOddLatticeDiscInRowOrder) {
  int i = 0;
  for (int y = 7; y >= -7; y -= 2) {
    for (int x = -7; x <= 7; x += 2) {
      if (x * x + y * y > 58) continue;
      ASSERT_LT(i, 52);
      EXPECT_EQ(kPattern52.offsets_px[static_cast<std::size_t>(i)].x, static_cast<float>(x)) << i;
      EXPECT_EQ(kPattern52.offsets_px[static_cast<std::size_t>(i)].y, static_cast<float>(y)) << i;
      ++i;
    }
  }
  EXPECT_EQ(i, 52);
  EXPECT_EQ(kPattern52.num_points, 52);
}

TEST(PatchPattern, Pattern51IsHalfScaleWith52Points) {
  EXPECT_EQ(kPattern51.num_points, 52);
  for (std::size_t i = 0; i < 52; ++i) {
    EXPECT_EQ(kPattern51.offsets_px[i].x, 0.5f * kPattern52.offsets_px[i].x);
    EXPECT_EQ(kPattern51.offsets_px[i].y, 0.5f * kPattern52.offsets_px[i].y);
  }
  EXPECT_EQ(kPattern51.offsets_px[0].x, -1.5f);  // index 0 of Pattern52 is (−3, 7)
  EXPECT_EQ(kPattern51.offsets_px[0].y, 3.5f);
}

TEST(PatchPattern, Pattern24IsTheDiamond) {
  EXPECT_EQ(kPattern24.num_points, 24);
  int i = 0;
  for (int y = 5; y >= -5; y -= 2) {
    for (int x = -5; x <= 5; x += 2) {
      if (std::abs(x) + std::abs(y) > 6) continue;
      EXPECT_EQ(kPattern24.offsets_px[static_cast<std::size_t>(i)].x, static_cast<float>(x)) << i;
      EXPECT_EQ(kPattern24.offsets_px[static_cast<std::size_t>(i)].y, static_cast<float>(y)) << i;
      ++i;
    }
  }
  EXPECT_EQ(i, 24);
}

TEST(PatchPattern, LookupByBasaltId) {
  EXPECT_EQ(find_patch_pattern(51), &kPattern51);
  EXPECT_EQ(find_patch_pattern(50)->offsets_px[0].x, -2.25f);
  EXPECT_EQ(find_patch_pattern(53), nullptr);
}

}  // namespace
}  // namespace vkvio::frontend
