// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/pyramid_pass.hpp"

#include <gtest/gtest.h>

#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cpu/image_pyramid.hpp"
#include "vkvio/frontend/vulkan/vulkan_test_support.hpp"

namespace vkvio::frontend::vulkan {
namespace {

// Independent spec-A.3 oracle (written from the formula, not from either implementation).
int reflect(int i, int n) {
  if (n <= 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}
Image16 reduce_by_formula(const Image16& src) {
  const int w[5] = {1, 4, 6, 4, 1};
  Image16 dst(src.width() >> 1, src.height() >> 1);
  for (int r = 0; r < dst.height(); ++r) {
    for (int c = 0; c < dst.width(); ++c) {
      uint32_t sum = 0;
      for (int j = -2; j <= 2; ++j) {
        for (int i = -2; i <= 2; ++i) {
          sum += static_cast<uint32_t>(w[i + 2] * w[j + 2]) *
                 src(reflect(2 * c + i, src.width()), reflect(2 * r + j, src.height()));
        }
      }
      dst(c, r) = static_cast<uint16_t>((sum + 128) >> 8);
    }
  }
  return dst;
}

// Compares against the formula oracle and the CPU frontend's pyramid, pixel by pixel.
void expect_bit_exact(const std::vector<Image16>& gpu, const Image16& level0, const char* what) {
  const cpu::ImagePyramid reference = cpu::build_pyramid(level0, static_cast<int>(gpu.size()) - 1);
  ASSERT_EQ(reference.num_levels(), static_cast<int>(gpu.size()));
  Image16 expected = level0;
  for (std::size_t l = 0; l < gpu.size(); ++l) {
    if (l > 0) expected = reduce_by_formula(expected);
    ASSERT_TRUE(reference.level(static_cast<int>(l)) == expected)
        << what << ": CPU pyramid differs from the formula at level " << l;
    ASSERT_EQ(gpu[l].width(), expected.width()) << what << " level " << l;
    ASSERT_EQ(gpu[l].height(), expected.height()) << what << " level " << l;
    for (int y = 0; y < expected.height(); ++y) {
      for (int x = 0; x < expected.width(); ++x) {
        ASSERT_EQ(gpu[l](x, y), expected(x, y))
            << what << " level " << l << " first bad pixel (" << x << ", " << y << ")";
      }
    }
  }
}

struct TileShape {
  uint32_t width;
  uint32_t height;
};

class PyramidPassTest : public ::testing::TestWithParam<TileShape> {};

TEST_P(PyramidPassTest, RandomImagesOfOddSizesAreBitExactOnAllLevels) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  const std::vector<Image16> images = {test::random_textured_image(751, 479, 1), test::random_textured_image(64, 40, 2),
                                       test::random_textured_image(37, 23, 3), test::random_textured_image(9, 9, 4)};
  // Batched and per camera, with level 0 copied in or read from the upload buffer by level 1
  // (which must then write every level-0 pixel: the atlas starts with 0xABCD everywhere).
  for (const bool batch : {true, false}) {
    for (const bool from_upload : {false, true}) {
      test::PyramidBuild how;
      how.batch_cameras = batch;
      how.level0_from_upload = from_upload;
      const auto pyramids = test::gpu_pyramids(*context, images, 4, GetParam().width, GetParam().height, how);
      for (std::size_t c = 0; c < images.size(); ++c) {
        expect_bit_exact(pyramids[c], images[c],
                         batch ? (from_upload ? "batched, level 0 from upload" : "batched")
                               : (from_upload ? "per camera, level 0 from upload" : "per camera"));
      }
    }
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

INSTANTIATE_TEST_SUITE_P(TileShapes, PyramidPassTest,
                         ::testing::Values(TileShape{8, 8}, TileShape{4, 16}, TileShape{32, 8}, TileShape{16, 1}));

// The fused pass (every level in one dispatch, or levels 2.. in one after the level-1 dispatch) with
// several tiles and workgroup sizes, on the same odd sizes (levels of 1 and 2 pixels, where
// reflect-101 folds more than once), batched and per camera, level 0 in the atlas or read from the
// upload buffer (16- and 8-bit).
struct FusedCase {
  uint32_t tile_width;
  uint32_t tile_height;
  uint32_t invocations;
};

class FusedPyramidTest : public ::testing::TestWithParam<FusedCase> {};

TEST_P(FusedPyramidTest, RandomImagesOfOddSizesAreBitExactOnAllLevels) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  std::vector<Image16> images = {test::random_textured_image(751, 479, 11), test::random_textured_image(64, 40, 12),
                                 test::random_textured_image(37, 23, 13), test::random_textured_image(9, 9, 14)};
  for (const bool eight_bit : {false, true}) {
    if (eight_bit) {
      for (Image16& image : images) {
        for (uint16_t& v : image.pixels()) v = static_cast<uint16_t>(v & 0xFF00u);
      }
    }
    for (const PyramidMode mode : {PyramidMode::Fused, PyramidMode::Level1ThenFused}) {
      for (const bool batch : {true, false}) {
        for (const bool from_upload : {false, true}) {
          // The level-1 dispatch's 8-bit reading is PyramidPass.EightBitLevelZero...'s.
          if (eight_bit && (!from_upload || mode == PyramidMode::Level1ThenFused)) continue;
          test::PyramidBuild how;
          how.batch_cameras = batch;
          how.level0_from_upload = from_upload;
          how.level0_8bit = eight_bit;
          how.mode = mode;
          how.fused_tile = FusedPyramidShape{GetParam().tile_width, GetParam().tile_height, GetParam().invocations, 0};
          bool fused_used = false;
          how.fused_used = &fused_used;
          const auto pyramids = test::gpu_pyramids(*context, images, 4, 8, 8, how);
          ASSERT_TRUE(fused_used);
          const std::string what = fmt::format(
              "{} {}x{}/{}{}{}{}", mode == PyramidMode::Fused ? "fused" : "level 1 then fused", GetParam().tile_width,
              GetParam().tile_height, GetParam().invocations, batch ? ", batched" : ", per camera",
              from_upload ? ", level 0 from upload" : "", eight_bit ? " (8-bit)" : "");
          for (std::size_t c = 0; c < images.size(); ++c) expect_bit_exact(pyramids[c], images[c], what.c_str());
        }
      }
    }
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

INSTANTIATE_TEST_SUITE_P(Tiles, FusedPyramidTest,
                         ::testing::Values(FusedCase{1, 1, 32}, FusedCase{4, 2, 37}, FusedCase{8, 4, 128},
                                           FusedCase{2, 4, 64}, FusedCase{16, 8, 100}));

// Any number of levels: fused where the device's shared memory holds a tile's ranges (the tile it
// picks), else (or where a camera's coarsest level is empty) the per-level dispatches, bit-exact
// either way; the occupancy seeds arrive too.
TEST(FusedPyramid, EveryLevelCountIsBitExactFusedOrFallingBack) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  const std::vector<Image16> images = {test::random_textured_image(381, 243, 21),
                                       test::random_textured_image(40, 35, 22)};
  for (int levels = 1; levels <= PyramidAtlas::kMaxLevels; ++levels) {
    for (const PyramidMode mode : {PyramidMode::Fused, PyramidMode::Level1ThenFused}) {
      const int first = mode == PyramidMode::Fused ? 0 : 1;
      std::vector<std::pair<int, int>> sizes;
      for (const auto& image : images) sizes.emplace_back(image.width(), image.height());
      const auto expected_shape = PyramidPass::fused_shape(context->info(), PyramidAtlas(sizes, levels), first);
      EXPECT_EQ(expected_shape.has_value(),
                levels - first >= 2 && (35 >> (levels - 1)) >= 1 &&
                    FusedPyramidShape::choose(context->info(), levels - 1 - first).has_value())
          << levels << " levels";
      test::PyramidBuild how;
      how.mode = mode;
      how.level0_from_upload = levels >= 2;
      for (uint32_t i = 0; i < 300; ++i) how.seeds.push_back(i * 2246822519u);
      std::vector<uint32_t> arrived;
      how.seeds_out = &arrived;
      bool fused_used = false;
      how.fused_used = &fused_used;
      const auto pyramids = test::gpu_pyramids(*context, images, levels, 8, 8, how);
      EXPECT_EQ(fused_used, expected_shape.has_value()) << levels << " levels";
      if (how.level0_from_upload) {
        EXPECT_EQ(arrived, how.seeds) << levels << " levels";
      }
      for (std::size_t c = 0; c < images.size(); ++c) {
        expect_bit_exact(pyramids[c], images[c], fmt::format("{} levels, first fused {}", levels, first).c_str());
      }
    }
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

TEST(FusedPyramid, TileTooLargeForTheDeviceIsAClearError) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  test::PyramidBuild how;
  how.mode = PyramidMode::Fused;
  how.fused_tile = FusedPyramidShape{64, 64, 0, 0};  // 571 KB of shared memory at 3 levels
  try {
    (void)test::gpu_pyramids(*context, {test::random_textured_image(64, 48, 3)}, 4, 8, 8, how);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fused pyramid tile 64x64 (3 levels) needs"), std::string::npos) << e.what();
  }
}

// 8-bit level 0 in the upload buffer (as an 8-bit decoder writes it) is the 16-bit image v << 8.
TEST(PyramidPass, EightBitLevelZeroFromTheUploadBufferIsBitExact) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  std::vector<Image16> images = {test::random_textured_image(751, 479, 7), test::random_textured_image(37, 23, 8),
                                 test::random_textured_image(64, 41, 9)};
  for (Image16& image : images) {
    for (uint16_t& v : image.pixels()) v = static_cast<uint16_t>(v & 0xFF00u);
  }
  for (const bool batch : {true, false}) {
    test::PyramidBuild how;
    how.batch_cameras = batch;
    how.level0_from_upload = true;
    how.level0_8bit = true;
    const auto pyramids = test::gpu_pyramids(*context, images, 4, context->info().subgroup_size, 8, how);
    for (std::size_t c = 0; c < images.size(); ++c) expect_bit_exact(pyramids[c], images[c], "8-bit level 0");
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

TEST(PyramidPass, LevelOneDispatchCopiesTheOccupancySeeds) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  const std::vector<Image16> images = {test::random_textured_image(40, 30, 5), test::random_textured_image(20, 12, 6)};
  for (const bool batch : {true, false}) {
    test::PyramidBuild how;
    how.batch_cameras = batch;
    how.level0_from_upload = true;
    for (uint32_t i = 0; i < 5000; ++i) how.seeds.push_back(i * 2654435761u);  // more words than invocations
    std::vector<uint32_t> arrived;
    how.seeds_out = &arrived;
    const auto pyramids = test::gpu_pyramids(*context, images, 3, 8, 8, how);
    EXPECT_EQ(arrived, how.seeds);
    for (std::size_t c = 0; c < images.size(); ++c) expect_bit_exact(pyramids[c], images[c], "with seeds");
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

void expect_real_stereo_pair_bit_exact(const gpu::Context& context, const std::vector<Image16>& images,
                                       const char* what) {
  for (const PyramidMode mode : {PyramidMode::Levels, PyramidMode::Fused, PyramidMode::Level1ThenFused}) {
    for (const bool from_upload : {false, true}) {
      test::PyramidBuild how;
      how.level0_from_upload = from_upload;
      how.mode = mode;  // with the device's own tile
      bool fused_used = false;
      how.fused_used = &fused_used;
      const auto pyramids = test::gpu_pyramids(context, images, 4, context.info().subgroup_size, 8, how);
      ASSERT_EQ(fused_used, mode != PyramidMode::Levels) << what;
      for (std::size_t c = 0; c < images.size(); ++c) expect_bit_exact(pyramids[c], images[c], what);
    }
  }
}

TEST(PyramidPass, RealEurocStereoFramesAreBitExact) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  const Image16 left = test::euroc_frame(0, 0), right = test::euroc_frame(1, 0);
  expect_real_stereo_pair_bit_exact(*context, {left, right}, "euroc");
  // Odd sizes at every level (741x375 → 370x187 → 185x93 → 92x46), where the border rule shows:
  // what KITTI's 1242x375 frames checked here before (they are not in the repository).
  expect_real_stereo_pair_bit_exact(*context, {test::crop(left, 5, 50, 741, 375), test::crop(right, 6, 55, 741, 375)},
                                    "euroc 741x375 crop");
  EXPECT_EQ(context->validation_message_count(), 0);
}

}  // namespace
}  // namespace vkvio::frontend::vulkan
