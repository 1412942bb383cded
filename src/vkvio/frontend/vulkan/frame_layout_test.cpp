// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan frontend's frame layout, without a GPU: cells, capacities, byte ranges that are
// aligned and never overlap, padded mask lists and the per-pass parameters derived from them.
#include "vkvio/frontend/vulkan/frame_layout.hpp"

#include <gtest/gtest.h>

#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"

namespace vkvio::frontend::vulkan {
namespace {

const std::vector<Eigen::Vector2i> kEuroc = {{752, 480}, {752, 480}};

TEST(FrameLayout, EurocCellsAndCapacities) {
  const FrameLayout l = make_frame_layout(kEuroc, FrontendConfig{});
  ASSERT_EQ(l.num_cameras(), 2);
  // 752 / 50 = 15 columns, 480 / 50 = 9 rows, centred: x from 1, y from 15.
  EXPECT_EQ(l.cells0(), 135u);
  EXPECT_EQ(l.grids[0].x_start, 1);
  EXPECT_EQ(l.grids[0].y_start, 15);
  EXPECT_EQ(l.total_cells, 270u);
  EXPECT_EQ(l.cell_offset, (std::vector<uint32_t>{0, 135}));
  EXPECT_EQ(l.k, 1u);
  EXPECT_EQ(l.points_capacity, 4096u);  // the floor: 8 · 270 cells · k is less
  EXPECT_EQ(l.atlas.num_levels(), 4);
  EXPECT_EQ(uint64_t{l.atlas_half_elements}, l.atlas.total_elements());
  EXPECT_EQ(l.atlas_base(0), 0u);
  EXPECT_EQ(l.atlas_base(1), l.atlas_half_elements);
  EXPECT_TRUE(l.batch_nonoverlap);
}

TEST(FrameLayout, CapacityGrowsWithCellsAndK) {
  FrontendConfig config;
  config.detection_grid_size_px = 20;
  config.detection_num_points_cell = 2;
  const FrameLayout l = make_frame_layout(kEuroc, config);
  EXPECT_EQ(l.cells0(), 37u * 24u);
  EXPECT_EQ(l.points_capacity, 8u * 2u * 37u * 24u * 2u);
}

TEST(FrameLayout, ByteRangesAreAlignedAndDisjoint) {
  for (const auto& sizes : {kEuroc, std::vector<Eigen::Vector2i>{{640, 480}, {320, 240}, {320, 240}, {1440, 1080}}}) {
    const FrameLayout l = make_frame_layout(sizes, FrontendConfig{});
    const std::size_t n = sizes.size();
    for (const uint64_t offset : {l.upload_inputs, l.upload_occupancy, l.upload_jobs, l.upload_indirect,
                                  l.results_detections, l.results_matches}) {
      EXPECT_EQ(offset % 256, 0u);
    }
    // Upload: images | track inputs | occupancy seeds | jobs | workgroup counts.
    EXPECT_GE(l.upload_inputs, l.atlas.level0_upload_bytes());
    EXPECT_GE(l.upload_occupancy, l.upload_inputs + n * l.points_capacity * sizeof(TrackInput));
    EXPECT_GE(l.upload_jobs, l.upload_occupancy + uint64_t{l.total_cells} * 4);
    EXPECT_EQ(l.jobs_bytes(), 2 * n * sizeof(TrackParams));
    EXPECT_GE(l.upload_indirect, l.upload_jobs + l.jobs_bytes());
    EXPECT_EQ(l.upload_bytes, l.upload_indirect + (n + 1) * 12);
    // Results: tracks | detection slots | matches.
    EXPECT_GE(l.results_detections, n * l.points_capacity * sizeof(TrackOutput));
    EXPECT_GE(l.results_matches, l.results_detections + uint64_t{l.total_cells} * l.k * sizeof(DetectionSlot));
    EXPECT_EQ(l.results_bytes, l.results_matches + n * l.cells0() * l.k * sizeof(TrackOutput));
    // Element indices of the last camera stay inside their ranges.
    const int last = static_cast<int>(n) - 1;
    EXPECT_LE((uint64_t{l.input_index(last)} + l.points_capacity) * sizeof(TrackInput), l.upload_occupancy);
    EXPECT_LE((uint64_t{l.track_output_index(last)} + l.points_capacity) * sizeof(TrackOutput), l.results_detections);
    EXPECT_LE((uint64_t{l.match_output_index(last)} + l.cells0() * l.k) * sizeof(TrackOutput), l.results_bytes);
  }
}

TEST(FrameLayout, MaskListsArePaddedToOneLength) {
  FrontendConfig config;
  config.masks = {{{0, 0, 10, 20}, {100, 50, 5, 5}}, {}, {{1, 2, 3, 4}}};
  const FrameLayout l = make_frame_layout({{640, 480}, {640, 480}, {640, 480}}, config);
  EXPECT_EQ(l.mask_stride, 2u);
  EXPECT_EQ(l.num_masks, (std::vector<uint32_t>{2, 0, 1}));
  EXPECT_EQ(l.mask_offset, (std::vector<uint32_t>{0, 2, 4}));
  const std::vector<float> expected = {0, 0, 10, 20, 100, 50, 5, 5,   // camera 0
                                       0, 0, 0,  0,  0,   0,  0, 0,   // camera 1: empty rects
                                       1, 2, 3,  4,  0,   0,  0, 0};  // camera 2, padded
  EXPECT_EQ(l.mask_rects, expected);
  const DetectParams batched = batched_nonoverlap_job(l, config, 0);
  EXPECT_EQ(batched.num_masks, 2u);  // the padded length: empty rects contain nothing
  EXPECT_EQ(batched.camera_mask_step, 2u);
  EXPECT_EQ(batched.camera_cell_step, l.cell_offset[2] - l.cell_offset[1]);
  EXPECT_EQ(batched.camera_image_step, l.atlas.level_offset(2, 0) - l.atlas.level_offset(1, 0));
}

TEST(FrameLayout, OtherCamerasOfDifferentSizesAreNotBatched) {
  const FrameLayout l = make_frame_layout({{640, 480}, {640, 480}, {320, 240}}, FrontendConfig{});
  EXPECT_FALSE(l.batch_nonoverlap);
}

TEST(FrameLayout, JobsPointAtTheFramesAtlasHalf) {
  FrontendConfig config;
  config.detection_nonoverlap = false;
  const FrameLayout l = make_frame_layout(kEuroc, config);
  const DetectParams d = detect_job(l, config, 1, 1);
  EXPECT_EQ(d.image_offset, l.atlas_half_elements + l.atlas.level_offset(1, 0));
  EXPECT_EQ(d.occupancy_offset, 135u);
  EXPECT_EQ(d.output_offset, l.results_detections / sizeof(DetectionSlot) + 135u);
  EXPECT_EQ(detect_job(l, config, 0, 0).image_offset, 0u);

  const TrackParams t = track_job(l, config, 0, 1, 0, l.atlas_half_elements);
  EXPECT_EQ(t.ref_offset, l.atlas.level_offset(0, 0));
  EXPECT_EQ(t.tgt_offset, l.atlas_half_elements + l.atlas.level_offset(1, 0));
  EXPECT_EQ(t.width0, 752u);
  EXPECT_EQ(t.tgt_height0, 480u);
  EXPECT_EQ(t.top_level, 3u);
  EXPECT_EQ(t.occupancy_offset, 135u);
  EXPECT_EQ(t.mark_occupancy, 0u);  // camera 1's cells matter only to non-overlap detection
  EXPECT_EQ(track_job(l, config, 1, 0, 0, 0).mark_occupancy, 1u);
}

}  // namespace
}  // namespace vkvio::frontend::vulkan
