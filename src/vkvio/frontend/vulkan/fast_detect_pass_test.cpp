// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"

#include <gtest/gtest.h>

#include <ostream>
#include <random>

#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/cpu/grid_detector.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"
#include "vkvio/frontend/vulkan/vulkan_test_support.hpp"

namespace vkvio::frontend::vulkan {
namespace {

struct DetectCase {
  int points_per_cell = 1;
  bool force_bitonic = false;
  int cell_px = 50;
  bool force_packed = false;  ///< 8-bit tile and scores even where the 8 B/px layout fits
};
void PrintTo(const DetectCase& c, std::ostream* os) {
  *os << "k=" << c.points_per_cell << " bitonic=" << c.force_bitonic << " cell=" << c.cell_px
      << "px packed_forced=" << c.force_packed;
}

/// Runs the GPU detector on `image` with the given cells occupied and returns the keypoints in
/// the CPU reference's order (cell order, then rank).
std::vector<NewKeypoint> gpu_detect(const gpu::Context& context, const Image16& image,
                                    const std::vector<uint8_t>& occupied, const FrontendConfig& config,
                                    const std::vector<MaskRect>& masks, const DetectCase& detect_case) {
  const DetectionGrid grid = make_detection_grid(image.width(), image.height(), config.detection_grid_size_px);
  const int k = config.detection_num_points_cell;
  const auto num_cells = static_cast<uint32_t>(grid.num_cells());
  gpu::Buffer atlas(context, image.size() * 2, gpu::MemoryDomain::Upload, "atlas");
  std::memcpy(atlas.mapped().data(), image.data(), image.size() * 2);
  gpu::Buffer occupancy(context, std::max<uint32_t>(num_cells, 1) * 4, gpu::MemoryDomain::Upload, "occupancy");
  for (uint32_t c = 0; c < num_cells; ++c) occupancy.mapped_as<uint32_t>()[c] = occupied[c];
  gpu::Buffer mask_buffer(context, std::max<std::size_t>(masks.size(), 1) * 16, gpu::MemoryDomain::Upload, "masks");
  for (std::size_t m = 0; m < masks.size(); ++m) {
    const float rect[4] = {masks[m].x, masks[m].y, masks[m].w, masks[m].h};
    std::memcpy(mask_buffer.mapped().data() + m * 16, rect, 16);
  }
  gpu::Buffer detections(context, std::max<uint32_t>(num_cells * static_cast<uint32_t>(k), 1) * 8,
                         gpu::MemoryDomain::Readback, "detections");
  FastDetectPass pass(context, config.detection_grid_size_px, k, 64, detect_case.force_bitonic,
                      detect_case.force_packed);
  if (detect_case.force_packed) {
    EXPECT_TRUE(pass.packed());
  }
  const gpu::DescriptorSet set = pass.make_set(atlas, occupancy, mask_buffer, detections);
  DetectParams params = grid_detect_params(grid, image.width(), image.height(), config);
  params.num_masks = static_cast<uint32_t>(masks.size());
  gpu::CommandRecorder recorder(context);
  recorder.begin();
  pass.record(recorder, set, params);
  recorder.to_host_barrier();
  recorder.end();
  recorder.submit_and_wait();
  detections.invalidate();
  std::vector<NewKeypoint> out;
  const auto slots = detections.mapped_as<const DetectionSlot>();
  for (uint32_t cell = 0; cell < num_cells; ++cell) {
    for (int r = 0; r < k; ++r) {
      const DetectionSlot& s = slots[cell * static_cast<uint32_t>(k) + static_cast<uint32_t>(r)];
      if (s.score != 0) out.push_back({static_cast<int>(cell), s.x(), s.y(), static_cast<int>(s.score)});
    }
  }
  return out;
}

void expect_same_detections(const gpu::Context& context, const Image16& image, const DetectCase& c,
                            const std::vector<MaskRect>& masks, float safe_radius_px, uint32_t seed) {
  FrontendConfig config;
  config.detection_grid_size_px = c.cell_px;
  config.detection_num_points_cell = c.points_per_cell;
  config.image_safe_radius_px = safe_radius_px;
  const DetectionGrid grid = make_detection_grid(image.width(), image.height(), c.cell_px);
  // About a third of the cells hold a tracked point (given to the CPU as the cell centre).
  std::mt19937 rng(seed);
  std::vector<uint8_t> occupied(static_cast<std::size_t>(grid.num_cells()), 0);
  std::vector<Eigen::Vector2f> existing;
  for (int cell = 0; cell < grid.num_cells(); ++cell) {
    if (rng() % 3 != 0) continue;
    occupied[static_cast<std::size_t>(cell)] = 1;
    existing.emplace_back(static_cast<float>(grid.x_start + (cell / grid.rows) * c.cell_px) + 0.5f * c.cell_px,
                          static_cast<float>(grid.y_start + (cell % grid.rows) * c.cell_px) + 0.5f * c.cell_px);
  }
  const std::vector<NewKeypoint> expected = cpu::detect_grid(image, existing, config, masks);
  const std::vector<NewKeypoint> actual = gpu_detect(context, image, occupied, config, masks, c);
  ASSERT_FALSE(expected.empty());
  ASSERT_EQ(actual.size(), expected.size()) << "k=" << c.points_per_cell << " bitonic=" << c.force_bitonic << " cell "
                                            << c.cell_px << " px, packed forced=" << c.force_packed;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(actual[i].cell, expected[i].cell) << "keypoint " << i;
    EXPECT_EQ(actual[i].x, expected[i].x) << "keypoint " << i << " cell " << expected[i].cell;
    EXPECT_EQ(actual[i].y, expected[i].y) << "keypoint " << i << " cell " << expected[i].cell;
    EXPECT_EQ(actual[i].score, expected[i].score) << "keypoint " << i << " cell " << expected[i].cell;
  }
}

class FastDetectPassTest : public ::testing::TestWithParam<DetectCase> {};

TEST_P(FastDetectPassTest, RandomImagesGiveTheCpuKeypointsScoresAndOrder) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  expect_same_detections(*context, test::random_textured_image(752, 480, 11), GetParam(), {}, 0, 1);
  expect_same_detections(*context, test::random_textured_image(643, 397, 12), GetParam(),
                         {{100, 80, 150, 90}, {400.5f, 0, 60, 400}}, 300, 2);
  EXPECT_EQ(context->validation_message_count(), 0);
}

INSTANTIATE_TEST_SUITE_P(Selections, FastDetectPassTest,
                         ::testing::Values(DetectCase{1, false, 50}, DetectCase{1, true, 50}, DetectCase{3, false, 50},
                                           DetectCase{2, false, 30}, DetectCase{1, false, 40}));

// The packed layout (4 pixels and 4 scores per shared word): forced on cells that fit unpacked,
// 43 px for a last word only partly used (43² = 1849 = 4·462 + 1), and the lite preset's 82 px,
// which are packed wherever their 61 992 B unpacked do not fit (lavapipe's 32 KiB, NVIDIA's 48 KiB).
INSTANTIATE_TEST_SUITE_P(PackedCells, FastDetectPassTest,
                         ::testing::Values(DetectCase{1, false, 50, true}, DetectCase{1, true, 50, true},
                                           DetectCase{3, false, 50, true}, DetectCase{2, false, 30, true},
                                           DetectCase{2, true, 43, true}, DetectCase{1, false, 82},
                                           DetectCase{1, true, 82}, DetectCase{4, false, 82}));

TEST(FastDetectPass, CellsArePackedOnlyWhereTheirFullLayoutDoesNotFit) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  // 50 px: 8 B · 2500 + 4 B · 512 candidates + 8 = 22 056 B, which every Vulkan device has (≥ 16 KiB
  // is the spec's minimum, but no device we run on has less than 32 KiB).
  if (context->info().shared_memory_bytes >= 22056) {
    EXPECT_FALSE(FastDetectPass(*context, 50, 1, 64).packed());
  }
  // 82 px: 8 B · 6724 + 4 B · 2048 + 8 = 61 992 B unpacked, 2 · 6724 + 8192 + 8 = 21 648 B packed.
  EXPECT_EQ(FastDetectPass(*context, 82, 1, 64).packed(), context->info().shared_memory_bytes < 61992);
  EXPECT_TRUE(FastDetectPass(*context, 50, 1, 64, false, true).packed());
}

TEST(FastDetectPass, RealEurocFramesGiveTheCpuKeypoints) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  for (int i : {0, 11}) expect_same_detections(*context, test::euroc_frame(0, i), DetectCase{1, false, 50}, {}, 0, 3);
  expect_same_detections(*context, test::euroc_frame(1, 6), DetectCase{4, false, 50}, {}, 0, 4);
  // KITTI's 30 px cells on a 741x375 crop (partial cells on both axes), which KITTI's 1242x375
  // frames (not in the repository) checked before.
  expect_same_detections(*context, test::crop(test::euroc_frame(0, 3), 5, 50, 741, 375), DetectCase{1, false, 30}, {},
                         0, 5);
  EXPECT_EQ(context->validation_message_count(), 0);
}

// The lite preset's cells (82 px, packed where the full layout does not fit) and forced packed
// cells on real EuRoC frames (data/euroc_v101_frames), k = 1 by atomic max and by sort, k > 1, with
// masks and a safe radius.
TEST(FastDetectPass, RealEurocFramesGiveTheCpuKeypointsInPackedCells) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  const std::vector<MaskRect> masks = {{0, 400, 752, 80}, {300.5f, 50, 90, 120}};
  for (int i : {0, 5, 11})
    expect_same_detections(*context, test::euroc_frame(0, i), DetectCase{1, false, 82}, {}, 0, 6);
  expect_same_detections(*context, test::euroc_frame(1, 2), DetectCase{1, true, 82}, masks, 0, 7);
  expect_same_detections(*context, test::euroc_frame(1, 9), DetectCase{3, false, 82}, masks, 330, 8);
  expect_same_detections(*context, test::euroc_frame(0, 7), DetectCase{4, false, 50, true}, masks, 0, 9);
  expect_same_detections(*context, test::euroc_frame(0, 10), DetectCase{1, false, 50, true}, {}, 0, 10);
  // KITTI's 30 px cells, forced packed, on a 741x375 crop (partial cells on both axes).
  expect_same_detections(*context, test::crop(test::euroc_frame(0, 4), 5, 50, 741, 375), DetectCase{2, false, 30, true},
                         {}, 0, 11);
  EXPECT_EQ(context->validation_message_count(), 0);
}

}  // namespace
}  // namespace vkvio::frontend::vulkan
