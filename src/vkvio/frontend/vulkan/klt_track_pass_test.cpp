// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "vkvio/frontend/cpu/grid_detector.hpp"
#include "vkvio/frontend/cpu/image_pyramid.hpp"
#include "vkvio/frontend/cpu/patch_tracker.hpp"
#include "vkvio/frontend/vulkan/vulkan_test_support.hpp"

namespace vkvio::frontend::vulkan {
namespace {

struct Agreement {
  int points = 0;
  int same_decision = 0;
  int accepted_both = 0;
  float max_error_px = 0;
};

/// Tracks `points` (reference px, guess px) from image `ref` into image `target` on the GPU and
/// with the CPU reference, and accumulates how well they agree.
void compare_tracks(const gpu::Context& context, TrackReduction reduction, const Image16& ref, const Image16& target,
                    const std::vector<TrackInput>& points, const FrontendConfig& config, Agreement& agreement) {
  const int num_levels = config.pyramid_levels + 1;
  const std::vector<std::pair<int, int>> sizes = {{ref.width(), ref.height()}, {target.width(), target.height()}};
  const PyramidAtlas layout(sizes, num_levels);
  gpu::Buffer atlas(context, layout.total_bytes(), gpu::MemoryDomain::DeviceLocal, "atlas");
  gpu::Buffer upload(context, layout.level0_upload_bytes(), gpu::MemoryDomain::Upload, "upload");
  gpu::Buffer inputs(context, points.size() * sizeof(TrackInput), gpu::MemoryDomain::Upload, "inputs");
  gpu::Buffer detections(context, 8, gpu::MemoryDomain::DeviceLocal, "detections");
  gpu::Buffer outputs(context, points.size() * sizeof(TrackOutput), gpu::MemoryDomain::Readback, "outputs");
  gpu::Buffer occupancy(context, 4, gpu::MemoryDomain::DeviceLocal, "occupancy");
  gpu::Buffer masks(context, 16, gpu::MemoryDomain::DeviceLocal, "masks");
  std::memcpy(inputs.mapped().data(), points.data(), points.size() * sizeof(TrackInput));
  const Image16* images[2] = {&ref, &target};
  PyramidPass pyramid(context, context.info().subgroup_size, 8);
  const PyramidPass::Bindings pyramid_bindings = pyramid.make_bindings(atlas, layout);
  KltTrackPass pass(context, *find_patch_pattern(config.patch_pattern), reduction);
  gpu::Buffer jobs(context, sizeof(TrackParams), gpu::MemoryDomain::Upload, "jobs");
  const gpu::DescriptorSet set = pass.make_set(atlas, inputs, detections, outputs, occupancy, masks, jobs, outputs);

  gpu::CommandRecorder recorder(context);
  recorder.begin();
  for (int c = 0; c < 2; ++c) {
    const auto bytes = images[c]->size() * sizeof(uint16_t);
    std::memcpy(upload.mapped().data() + layout.level0_upload_offset_bytes(c), images[c]->data(), bytes);
    recorder.copy(upload, atlas, bytes, layout.level0_upload_offset_bytes(c), uint64_t{layout.level_offset(c, 0)} * 2);
  }
  recorder.transfer_to_compute_barrier();
  pyramid.record(recorder, pyramid_bindings);
  TrackParams params{};
  params.ref_offset = layout.level_offset(0, 0);
  params.tgt_offset = layout.level_offset(1, 0);
  params.width0 = static_cast<uint32_t>(ref.width());
  params.height0 = static_cast<uint32_t>(ref.height());
  params.tgt_width0 = static_cast<uint32_t>(target.width());
  params.tgt_height0 = static_cast<uint32_t>(target.height());
  params.num_points = static_cast<uint32_t>(points.size());
  params.top_level = static_cast<uint32_t>(config.pyramid_levels);
  params.max_iterations = static_cast<uint32_t>(config.max_iterations);
  params.max_recovered_dist2 = config.max_recovered_dist2_px2;
  std::memcpy(jobs.mapped().data(), &params, sizeof(params));
  pass.record(recorder, set, 0, 1, params.num_points);
  recorder.to_host_barrier();
  recorder.end();
  recorder.submit_and_wait();
  outputs.invalidate();

  const cpu::ImagePyramid ref_pyramid = cpu::build_pyramid(ref, config.pyramid_levels);
  const cpu::ImagePyramid target_pyramid = cpu::build_pyramid(target, config.pyramid_levels);
  const auto results = outputs.mapped_as<const TrackOutput>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto expected = cpu::track_point(ref_pyramid, target_pyramid, {points[i].ref_x, points[i].ref_y},
                                           {points[i].guess_x, points[i].guess_y}, config);
    const bool gpu_accepted = results[i].accepted != 0;
    ++agreement.points;
    if (gpu_accepted == expected.has_value()) ++agreement.same_decision;
    if (gpu_accepted && expected) {
      ++agreement.accepted_both;
      const float error = (Eigen::Vector2f(results[i].x, results[i].y) - *expected).norm();
      agreement.max_error_px = std::max(agreement.max_error_px, error);
    }
  }
}

/// Points where the CPU detector finds corners (all cells, k = 4), with guesses offset by `shift`.
std::vector<TrackInput> corners_of(const Image16& image, int cell_px, Eigen::Vector2f shift, int per_cell = 2) {
  FrontendConfig config;
  config.detection_grid_size_px = cell_px;
  config.detection_num_points_cell = per_cell;
  std::vector<TrackInput> points;
  for (const auto& kp : cpu::detect_grid(image, {}, config)) {
    const auto x = static_cast<float>(kp.x), y = static_cast<float>(kp.y);
    points.push_back({x, y, x + shift.x(), y + shift.y()});
  }
  return points;
}

Image16 shifted(const Image16& image, int dx, int dy) {
  Image16 out(image.width(), image.height());
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      out(x, y) = image(std::clamp(x - dx, 0, image.width() - 1), std::clamp(y - dy, 0, image.height() - 1));
    }
  }
  return out;
}

void expect_agreement(const Agreement& a, const char* what, float max_error_px = 0.01f) {
  std::cout << what << ": " << a.points << " points, same decision " << a.same_decision << ", accepted by both "
            << a.accepted_both << ", max position difference " << a.max_error_px << " px\n";
  ASSERT_GT(a.points, 50) << what;
  EXPECT_GT(a.accepted_both, a.points / 4) << what << ": too few accepted tracks to compare";
  // Same float32 operations in a different summation order: decisions flip only at thresholds.
  EXPECT_GE(a.same_decision, static_cast<int>(0.995 * a.points))
      << what << ": " << a.same_decision << " of " << a.points;
  EXPECT_LT(a.max_error_px, max_error_px) << what;
}

class KltTrackPassTest : public ::testing::TestWithParam<TrackReduction> {};

TEST_P(KltTrackPassTest, RandomImageShiftedByKnownFlowMatchesTheCpuTracker) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  if (GetParam() == TrackReduction::Subgroup && !context->info().has_subgroup_arithmetic()) {
    GTEST_SKIP() << "device lacks subgroup arithmetic";
  }
  FrontendConfig config;
  const Image16 ref = test::random_textured_image(640, 480, 21);
  const Image16 target = shifted(ref, 3, -2);
  Agreement agreement;
  compare_tracks(*context, GetParam(), ref, target, corners_of(ref, 50, {0, 0}, 1), config, agreement);
  compare_tracks(*context, GetParam(), ref, target, corners_of(ref, 50, {2.5f, -1.5f}, 1), config, agreement);
  expect_agreement(agreement, "random shifted");
  EXPECT_EQ(context->validation_message_count(), 0);
}

TEST_P(KltTrackPassTest, RealEurocTemporalAndStereoMatchTheCpuTracker) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  if (GetParam() == TrackReduction::Subgroup && !context->info().has_subgroup_arithmetic()) {
    GTEST_SKIP() << "device lacks subgroup arithmetic";
  }
  FrontendConfig euroc;
  Agreement agreement;
  const Image16 e0 = test::euroc_frame(0, 0);
  compare_tracks(*context, GetParam(), e0, test::euroc_frame(0, 11), corners_of(e0, 50, {0, 0}), euroc, agreement);
  compare_tracks(*context, GetParam(), e0, test::euroc_frame(1, 0), corners_of(e0, 50, {0, 0}), euroc, agreement);
  expect_agreement(agreement, "real EuRoC frames");
  EXPECT_EQ(context->validation_message_count(), 0);
}

// KITTI's large inter-frame motion (a car at ~10 Hz), which the static EuRoC excerpt lacks.
TEST_P(KltTrackPassTest, RealKittiTemporalMatchesTheCpuTracker) {
  VKVIO_REQUIRE_REAL_KITTI();
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  if (GetParam() == TrackReduction::Subgroup && !context->info().has_subgroup_arithmetic()) {
    GTEST_SKIP() << "device lacks subgroup arithmetic";
  }
  FrontendConfig kitti;
  kitti.pyramid_levels = 3;
  Agreement agreement;
  const Image16 k0 = test::kitti_frame(0, 0);
  compare_tracks(*context, GetParam(), k0, test::kitti_frame(0, 1), corners_of(k0, 30, {0, 0}), kitti, agreement);
  expect_agreement(agreement, "real KITTI frames");
  EXPECT_EQ(context->validation_message_count(), 0);
}

// Level and iteration counts other than Basalt's defaults (0 iterations included: the templates'
// checks alone decide) run through the same pipeline and must still match the CPU tracker.
TEST_P(KltTrackPassTest, FiveLevelsAndOtherIterationCountsMatchTheCpuTracker) {
  VKVIO_REQUIRE_VULKAN();
  auto context = gpu::test::make_test_context();
  if (GetParam() == TrackReduction::Subgroup && !context->info().has_subgroup_arithmetic()) {
    GTEST_SKIP() << "device lacks subgroup arithmetic";
  }
  const Image16 ref = test::random_textured_image(640, 480, 22);
  const Image16 target = shifted(ref, -4, 3);
  const std::vector<TrackInput> points = corners_of(ref, 50, {-3.0f, 2.5f}, 1);
  for (const int iterations : {0, 2, 7}) {
    FrontendConfig config;
    config.pyramid_levels = 4;
    config.max_iterations = iterations;
    Agreement agreement;
    compare_tracks(*context, GetParam(), ref, target, points, config, agreement);
    // Tighter than the other tests (≈ 1e-4 px here): a wrong sum on one level (the top one's
    // Jacobian sum taken from another level) still converges, to 1e-3 px after 2 iterations.
    expect_agreement(agreement, fmt::format("5 levels, {} iterations", iterations).c_str(), 5e-4f);
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

INSTANTIATE_TEST_SUITE_P(Reductions, KltTrackPassTest,
                         ::testing::Values(TrackReduction::Subgroup, TrackReduction::SharedMemory),
                         [](const auto& test_info) {
                           return test_info.param == TrackReduction::Subgroup ? "subgroup" : "shared";
                         });

}  // namespace
}  // namespace vkvio::frontend::vulkan
