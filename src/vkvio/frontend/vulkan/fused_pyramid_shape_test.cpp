// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/fused_pyramid_shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace vkvio::frontend::vulkan {
namespace {

gpu::DeviceInfo device(uint32_t shared_bytes, VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU) {
  gpu::DeviceInfo info;
  info.type = type;
  info.shared_memory_bytes = shared_bytes;
  info.max_workgroup_invocations = 1024;
  info.max_workgroup_size[0] = 1024;
  return info;
}

// Known answers: a tile of 16 x 16 level-3 pixels needs 8·16 + 21 = 149 level-0 pixels a side
// (149 rows of 76 words, packed), the horizontal sums of 4·16 + 9 = 73 level-1 columns over 149
// rows, then 73 x 73 level-1 pixels and level 2's 35 columns of sums over 73 rows; 4 bytes a word.
TEST(FusedPyramidShape, SharedMemoryAndReadFactorOfKnownTiles) {
  EXPECT_EQ(FusedPyramidShape::shared_bytes_for(16, 16, 3), 4u * std::max({149 * 76, 149 * 73, 73 * 73 + 73 * 35}));
  EXPECT_EQ(FusedPyramidShape::shared_bytes_for(16, 8, 3), 4u * (85 * 76));
  EXPECT_EQ(FusedPyramidShape::shared_bytes_for(16, 1, 1), 4u * std::max({5 * 19, 5 * 16, 16 * 1}));
  EXPECT_DOUBLE_EQ(FusedPyramidShape::level0_read_factor(8, 8, 3), 85.0 * 85.0 / (64.0 * 64.0));
}

// 48 KiB (NVIDIA) holds 16 x 16 at 3 levels; 32 KiB (lavapipe) 16 x 8, wider before taller.
TEST(FusedPyramidShape, PicksTheTileWithTheFewestHaloReadsThatFits) {
  const auto gpu = FusedPyramidShape::choose(device(49152), 3);
  ASSERT_TRUE(gpu.has_value());
  EXPECT_EQ(gpu->tile_width, 16u);
  EXPECT_EQ(gpu->tile_height, 16u);
  EXPECT_EQ(gpu->invocations, 256u);
  EXPECT_EQ(gpu->shared_bytes, FusedPyramidShape::shared_bytes_for(16, 16, 3));
  const auto cpu = FusedPyramidShape::choose(device(32768, VK_PHYSICAL_DEVICE_TYPE_CPU), 3);
  ASSERT_TRUE(cpu.has_value());
  EXPECT_EQ(cpu->tile_width, 16u);
  EXPECT_EQ(cpu->tile_height, 8u);
  EXPECT_EQ(cpu->invocations, 128u);
  // Whatever is picked fits and no fitting candidate reads less.
  for (int reductions = 1; reductions <= 7; ++reductions) {
    for (const uint32_t bytes : {16384u, 32768u, 49152u, 65536u, 232448u}) {
      const auto shape = FusedPyramidShape::choose(device(bytes), reductions);
      if (!shape) {
        EXPECT_GT(FusedPyramidShape::shared_bytes_for(1, 1, reductions), bytes) << reductions << " levels";
        continue;
      }
      EXPECT_LE(shape->shared_bytes, bytes);
      for (const uint32_t w : {1u, 2u, 4u, 8u, 16u}) {
        for (const uint32_t h : {1u, 2u, 4u, 8u, 16u}) {
          if (FusedPyramidShape::shared_bytes_for(w, h, reductions) > bytes) continue;
          EXPECT_GE(FusedPyramidShape::level0_read_factor(w, h, reductions),
                    FusedPyramidShape::level0_read_factor(shape->tile_width, shape->tile_height, reductions));
        }
      }
    }
  }
}

TEST(FusedPyramidShape, NoShapeForManyLevelsOrNone) {
  EXPECT_FALSE(FusedPyramidShape::choose(device(49152), 7).has_value());  // 1 x 1 needs 509 x 509 level-0 pixels
  EXPECT_FALSE(FusedPyramidShape::choose(device(16384), 6).has_value());
  const auto big = FusedPyramidShape::choose(device(232448), 3);  // no tile above 16 x 16
  ASSERT_TRUE(big.has_value());
  EXPECT_EQ(big->tile_width, 16u);
  EXPECT_EQ(big->tile_height, 16u);
  EXPECT_FALSE(FusedPyramidShape::choose(device(49152), 0).has_value());
  EXPECT_FALSE(FusedPyramidShape::choose(device(49152), 8).has_value());
  gpu::DeviceInfo tiny = device(49152);
  tiny.max_workgroup_invocations = 64;
  EXPECT_EQ(FusedPyramidShape::choose(tiny, 3)->invocations, 64u);
}

}  // namespace
}  // namespace vkvio::frontend::vulkan
