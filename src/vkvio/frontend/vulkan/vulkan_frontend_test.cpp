// SPDX-License-Identifier: BSD-3-Clause
// The whole frontend against the CPU reference: same ids, same detections, tracks within float
// tolerance, frame after frame (so occupancy, id assignment, matching and the epipolar check agree).
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <thread>

#include "vkvio/frontend/cpu/cpu_frontend.hpp"
#include "vkvio/frontend/vulkan/vulkan_test_support.hpp"

namespace vkvio::frontend::vulkan {
namespace {

struct Comparison {
  int ids_both = 0;
  int ids_only_one = 0;
  float max_error_px = 0;
  int first_frame_differences = 0;
};

void compare_runs(const FrontendConfig& config, const camera::Calibration& calib, const std::vector<FrameSet>& frames,
                  Comparison& c, const VulkanTuning& tuning = {}) {
  cpu::CpuFrontend cpu_frontend(config, calib);
  VulkanFrontend gpu_frontend(config, calib, gpu::test::test_context_options(), tuning);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameObservations expected = cpu_frontend.process(frames[f]);
    const FrameObservations actual = gpu_frontend.process(frames[f]);
    ASSERT_EQ(actual.cams.size(), expected.cams.size());
    for (std::size_t cam = 0; cam < expected.cams.size(); ++cam) {
      std::map<KeypointId, Eigen::Vector2f> cpu_points;
      for (const Keypoint& kp : expected.cams[cam]) cpu_points[kp.id] = kp.px;
      for (std::size_t i = 1; i < actual.cams[cam].size(); ++i) {
        ASSERT_LT(actual.cams[cam][i - 1].id, actual.cams[cam][i].id) << "ids must ascend";
      }
      for (const Keypoint& kp : actual.cams[cam]) {
        const auto it = cpu_points.find(kp.id);
        if (it == cpu_points.end()) {
          ++c.ids_only_one;
          if (f == 0) ++c.first_frame_differences;
          continue;
        }
        ++c.ids_both;
        c.max_error_px = std::max(c.max_error_px, (kp.px - it->second).norm());
        cpu_points.erase(it);
      }
      c.ids_only_one += static_cast<int>(cpu_points.size());
      if (f == 0) c.first_frame_differences += static_cast<int>(cpu_points.size());
    }
  }
  EXPECT_EQ(gpu_frontend.validation_message_count(), 0);
}

void expect_parity(const Comparison& c, const char* what) {
  std::cout << what << ": " << c.ids_both << " keypoints in both, " << c.ids_only_one << " in one only, max position "
            << "difference " << c.max_error_px << " px\n";
  ASSERT_GT(c.ids_both, 100) << what;
  EXPECT_EQ(c.first_frame_differences, 0) << what << ": the first frame is integer detection + matching";
  // ≥ 99.5 % of the keypoints with the same id (a flipped track decision changes later cells).
  EXPECT_LE(c.ids_only_one, static_cast<int>(0.005 * (c.ids_both + c.ids_only_one))) << what;
  EXPECT_LT(c.max_error_px, 0.01f) << what;
}

// Same ids in the same order, positions within float tolerance, every camera; the points compared.
int expect_same_keypoints(const FrameObservations& actual, const FrameObservations& expected, std::size_t frame) {
  int compared = 0;
  EXPECT_EQ(actual.cams.size(), expected.cams.size()) << "frame " << frame;
  for (std::size_t cam = 0; cam < std::min(actual.cams.size(), expected.cams.size()); ++cam) {
    EXPECT_EQ(actual.cams[cam].size(), expected.cams[cam].size()) << "frame " << frame << ", camera " << cam;
    for (std::size_t i = 0; i < std::min(actual.cams[cam].size(), expected.cams[cam].size()); ++i) {
      EXPECT_EQ(actual.cams[cam][i].id, expected.cams[cam][i].id) << "frame " << frame;
      EXPECT_LT((actual.cams[cam][i].px - expected.cams[cam][i].px).norm(), 0.01f) << "frame " << frame;
      ++compared;
    }
  }
  return compared;
}

class VulkanFrontendTest : public ::testing::TestWithParam<VulkanVariant> {
 protected:
  void SetUp() override {
    VKVIO_REQUIRE_VULKAN();
    config_.vulkan_variant = GetParam();
  }
  FrontendConfig config_;
};

TEST_P(VulkanFrontendTest, SyntheticStereoSequenceMatchesTheCpuFrontend) {
  Comparison c;
  compare_runs(config_, test::pinhole_rig(2, 640, 480), test::synthetic_frames(2, 640, 480, 4), c);
  expect_parity(c, "synthetic stereo");
}

// One camera: no matching pass, so cam0's detection writes its slots straight to host memory.
TEST_P(VulkanFrontendTest, MonocularSequenceMatchesTheCpuFrontend) {
  Comparison c;
  compare_runs(config_, test::pinhole_rig(1, 640, 480), test::synthetic_frames(1, 640, 480, 4), c);
  expect_parity(c, "monocular");
}

TEST_P(VulkanFrontendTest, FourCamerasWithMasksAndTwoPointsPerCellMatchTheCpuFrontend) {
  config_.detection_num_points_cell = 2;
  config_.detection_grid_size_px = 40;
  config_.masks = {{{0, 400, 640, 80}}, {}, {{300, 0, 40, 480}}, {}};
  Comparison c;
  compare_runs(config_, test::pinhole_rig(4, 512, 480), test::synthetic_frames(4, 512, 480, 3), c);
  expect_parity(c, "4 cameras, masks, k=2");
}

TEST_P(VulkanFrontendTest, RealEurocStereoFramesMatchTheCpuFrontend) {
  Comparison c;
  compare_runs(config_, test::euroc_ds_calibration(), test::real_stereo_frames(false, {0, 3, 6, 9, 11}), c);
  expect_parity(c, "EuRoC");
}

TEST_P(VulkanFrontendTest, RealKittiStereoFramesMatchTheCpuFrontend) {
  VKVIO_REQUIRE_REAL_KITTI();
  config_.detection_grid_size_px = 30;
  config_.epipolar_error = 0.001f;
  Comparison c;
  compare_runs(config_, test::kitti_calibration(), test::real_stereo_frames(true, {0, 1, 2, 3}), c);
  expect_parity(c, "KITTI");
}

TEST_P(VulkanFrontendTest, ReprojectionMatchingGuessesMatchTheCpuFrontend) {
  config_.matching_guess = MatchingGuess::ReprojectFixedDepth;
  config_.matching_default_depth_m = 3.0;
  Comparison c;
  compare_runs(config_, test::euroc_ds_calibration(), test::real_stereo_frames(false, {0, 5, 11}), c);
  expect_parity(c, "EuRoC, reprojection guesses");
}

// The lite preset's 82 px cells, which are packed in shared memory wherever their 8 B/px layout
// does not fit (lavapipe, NVIDIA), with its lower threshold and fewer iterations.
TEST_P(VulkanFrontendTest, LitePresetMatchesTheCpuFrontend) {
  apply_lite_preset(config_);
  Comparison c;
  compare_runs(config_, test::pinhole_rig(2, 640, 480), test::synthetic_frames(2, 640, 480, 4), c);
  expect_parity(c, "synthetic stereo, lite preset");
}

TEST_P(VulkanFrontendTest, RealEurocStereoFramesWithTheLitePresetMatchTheCpuFrontend) {
  apply_lite_preset(config_);
  Comparison c;
  compare_runs(config_, test::euroc_ds_calibration(), test::real_stereo_frames(false, {0, 2, 4, 6, 8, 10, 11}), c);
  expect_parity(c, "EuRoC, lite preset");
}

// The speed switches change no result: every one off (the way the frontend ran before them).
TEST_P(VulkanFrontendTest, EverySpeedSwitchOffStillMatchesTheCpuFrontend) {
  config_.detection_num_points_cell = 2;
  config_.detection_grid_size_px = 40;
  config_.masks = {{{0, 400, 640, 80}}, {}, {{300, 0, 40, 480}}, {}};
  const VulkanTuning off{.spin_wait_ms = 0,
                         .batch_cameras = false,
                         .level0_from_upload = false,
                         .narrow_8bit_input = false,
                         .prerecord = false,
                         .results_to_host = false,
                         .prepare_at_construction = false,
                         .detect_before_matching = false};
  Comparison c;
  compare_runs(config_, test::pinhole_rig(4, 512, 480), test::synthetic_frames(4, 512, 480, 3), c, off);
  expect_parity(c, "4 cameras, masks, k=2, speed switches off");
}

// Every pyramid level in one dispatch (8-bit level 0 read from the upload buffer), per camera too,
// and levels 2.. in one after the level-1 dispatch.
TEST_P(VulkanFrontendTest, RealEurocStereoFramesWithTheFusedPyramidMatchTheCpuFrontend) {
  for (const bool batch : {true, false}) {
    Comparison c;
    compare_runs(config_, test::euroc_ds_calibration(), test::real_stereo_frames(false, {0, 3, 6, 9, 11}), c,
                 VulkanTuning{.batch_cameras = batch, .pyramid = PyramidMode::Fused});
    expect_parity(c, batch ? "EuRoC, fused pyramid" : "EuRoC, fused pyramid per camera");
  }
  Comparison c;
  compare_runs(config_, test::euroc_ds_calibration(), test::real_stereo_frames(false, {0, 3, 6, 9, 11}), c,
               VulkanTuning{.pyramid = PyramidMode::Level1ThenFused, .fused_tile_width = 4, .fused_tile_height = 8});
  expect_parity(c, "EuRoC, level 1 then fused, 4x8 tiles");
}

// Pre-recorded frames that copy their results and dispatch per camera (each count indirect), write
// no timestamps, and read 16-bit level 0 in the level-1 dispatch.
TEST_P(VulkanFrontendTest, PrerecordedPerCameraFramesWithCopiedResultsMatchTheCpuFrontend) {
  const VulkanTuning tuning{
      .batch_cameras = false, .level0_from_upload_16bit = true, .results_to_host = false, .gpu_timestamps = false};
  Comparison c;
  compare_runs(config_, test::pinhole_rig(2, 640, 480), test::synthetic_frames(2, 640, 480, 4), c, tuning);
  expect_parity(c, "synthetic stereo, pre-recorded per camera, copied results");
}

INSTANTIATE_TEST_SUITE_P(Variants, VulkanFrontendTest,
                         ::testing::Values(VulkanVariant::Subgroup, VulkanVariant::Shared), [](const auto& test_info) {
                           return test_info.param == VulkanVariant::Subgroup ? "subgroup" : "shared";
                         });

TEST(VulkanFrontend, IncompleteFrameIsSkippedAndTrackingResumesAsOnTheCpu) {
  VKVIO_REQUIRE_VULKAN();
  FrontendConfig config;
  const auto calib = test::pinhole_rig(2, 320, 240);
  auto frames = test::synthetic_frames(2, 320, 240, 3);
  frames[1].images[1] = Image16();  // camera 1 missing: Basalt skips the whole frame
  VulkanFrontend gpu_frontend(config, calib, gpu::test::test_context_options());
  cpu::CpuFrontend cpu_frontend(config, calib);
  for (const FrameSet& frame : frames) {
    const FrameObservations actual = gpu_frontend.process(frame);
    const FrameObservations expected = cpu_frontend.process(frame);
    expect_same_keypoints(actual, expected, frame.frame_index);
    if (frame.frame_index == 1) {
      EXPECT_TRUE(actual.cams[0].empty() && actual.cams[1].empty());
    }
  }
  EXPECT_EQ(gpu_frontend.validation_message_count(), 0);
}

// The backend's predicted positions start each listed id's tracking, as on the CPU: ids of every
// third point moved far off (so that their tracks change), others nudged, some not listed, and an
// id the frontend does not have.
TEST(VulkanFrontend, PredictedPositionsStartTrackingAsOnTheCpu) {
  VKVIO_REQUIRE_VULKAN();
  const FrontendConfig config;
  const auto calib = test::pinhole_rig(2, 320, 240);
  const auto frames = test::synthetic_frames(2, 320, 240, 5);
  VulkanFrontend gpu_frontend(config, calib, gpu::test::test_context_options());
  VulkanFrontend unpredicted(config, calib, gpu::test::test_context_options());
  cpu::CpuFrontend cpu_frontend(config, calib);
  FrameObservations previous;
  int compared = 0, changed_by_prediction = 0;
  for (const FrameSet& frame : frames) {
    KeypointsPerCamera prediction(previous.cams.size());
    for (std::size_t cam = 0; cam < previous.cams.size(); ++cam) {
      for (const Keypoint& kp : previous.cams[cam]) {
        if (kp.id % 3 == 1) continue;  // not listed: starts at its previous position
        const Eigen::Vector2f offset = kp.id % 3 == 0 ? Eigen::Vector2f(25.0f, -20.0f) : Eigen::Vector2f(0.4f, -0.3f);
        prediction[cam].push_back({kp.id, kp.px + offset, kp.score});
      }
      prediction[cam].push_back({KeypointId{1} << 40, Eigen::Vector2f(10, 10), 1.0f});  // no such point
    }
    const KeypointsPerCamera* guess = previous.cams.empty() ? nullptr : &prediction;
    const FrameObservations actual = gpu_frontend.process(frame, guess);
    const FrameObservations expected = cpu_frontend.process(frame, guess);
    const FrameObservations without = unpredicted.process(frame);
    compared += expect_same_keypoints(actual, expected, frame.frame_index);
    for (std::size_t cam = 0; cam < 2; ++cam) {
      bool same = actual.cams[cam].size() == without.cams[cam].size();
      for (std::size_t i = 0; same && i < actual.cams[cam].size(); ++i) {
        same = actual.cams[cam][i].id == without.cams[cam][i].id && actual.cams[cam][i].px == without.cams[cam][i].px;
      }
      changed_by_prediction += same ? 0 : 1;
    }
    previous = actual;
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(changed_by_prediction, 0) << "the far-off predictions must lose or move tracks";
  EXPECT_EQ(gpu_frontend.validation_message_count(), 0);
}

// Images written in place (input_images / input_images8 + process_in_place) give exactly what
// process() gives: 16-bit copied or read by the level-1 dispatch, 8-bit read by the GPU, and 8-bit
// widened on the host (copy path).
TEST(VulkanFrontend, ImagesWrittenInPlaceGiveTheSameResultAsCopiedOnes) {
  VKVIO_REQUIRE_VULKAN();
  FrontendConfig config;
  const auto calib = test::pinhole_rig(2, 320, 240);
  auto frames = test::synthetic_frames(2, 320, 240, 4);
  for (FrameSet& frame : frames) {  // 8-bit content (as from an 8-bit camera), so all three agree
    for (Image16& image : frame.images) {
      for (uint16_t& v : image.pixels()) v = static_cast<uint16_t>(v & 0xFF00u);
    }
  }
  struct Mode {
    const char* name;
    InputFormat format;
    bool level0_from_upload;
    bool level0_from_upload_16bit;
    PyramidMode pyramid = PyramidMode::Levels;  // fused against the levels of `copying`: the same, bit for bit
  };
  for (const Mode mode :
       {Mode{"16-bit, copy path", InputFormat::Gray16, true, false},
        Mode{"16-bit, read by level 1", InputFormat::Gray16, true, true},
        Mode{"8-bit", InputFormat::Gray8, true, false}, Mode{"8-bit, copy path", InputFormat::Gray8, false, false},
        Mode{"16-bit, copy path, fused pyramid", InputFormat::Gray16, true, false, PyramidMode::Fused},
        Mode{"16-bit, read by the fused pyramid", InputFormat::Gray16, true, true, PyramidMode::Fused},
        Mode{"8-bit, fused pyramid", InputFormat::Gray8, true, false, PyramidMode::Fused},
        Mode{"8-bit, level 1 then fused", InputFormat::Gray8, true, false, PyramidMode::Level1ThenFused}}) {
    VulkanTuning tuning;
    tuning.level0_from_upload = mode.level0_from_upload;
    tuning.level0_from_upload_16bit = mode.level0_from_upload_16bit;
    tuning.pyramid = mode.pyramid;
    VulkanFrontend copying(config, calib, gpu::test::test_context_options());
    VulkanFrontend in_place(config, calib, gpu::test::test_context_options(), tuning);
    int points = 0;
    for (const FrameSet& frame : frames) {
      for (std::size_t cam = 0; cam < 2; ++cam) {
        const Image16& image = frame.images[cam];
        if (mode.format == InputFormat::Gray16) {
          const ImageView<uint16_t> view = in_place.input_images().at(cam);
          ASSERT_EQ(view.width, 320);
          ASSERT_EQ(view.height, 240);
          for (int y = 0; y < 240; ++y) std::copy_n(&image(0, y), 320, view.row(y));
        } else {
          const ImageView<uint8_t> view = in_place.input_images8().at(cam);
          ASSERT_EQ(view.width, 320);
          for (int y = 0; y < 240; ++y) {
            for (int x = 0; x < 320; ++x) view(x, y) = static_cast<uint8_t>(image(x, y) >> 8);
          }
        }
      }
      const FrameObservations expected = copying.process(frame);
      const FrameObservations actual = in_place.process_in_place(frame.t_ns, frame.frame_index, nullptr, mode.format);
      EXPECT_EQ(actual.t_ns, expected.t_ns);
      ASSERT_EQ(actual.cams.size(), expected.cams.size());
      for (std::size_t cam = 0; cam < 2; ++cam) {
        ASSERT_EQ(actual.cams[cam].size(), expected.cams[cam].size()) << mode.name << ", frame " << frame.frame_index;
        for (std::size_t i = 0; i < actual.cams[cam].size(); ++i) {
          EXPECT_EQ(actual.cams[cam][i].id, expected.cams[cam][i].id) << mode.name;
          EXPECT_EQ(actual.cams[cam][i].px, expected.cams[cam][i].px) << mode.name;
        }
        points += static_cast<int>(actual.cams[cam].size());
      }
    }
    EXPECT_GT(points, 100) << mode.name;
    EXPECT_EQ(copying.validation_message_count(), 0);
    EXPECT_EQ(in_place.validation_message_count(), 0);
  }
}

// process() writes frames of 8-bit content as 8-bit pixels and gives exactly what the 16-bit copy
// gives; at the first frame of 16-bit content it copies 16 bits, and keeps doing so.
TEST(VulkanFrontend, EightBitContentIsCopiedNarrowWithTheSameResult) {
  VKVIO_REQUIRE_VULKAN();
  const auto calib = test::pinhole_rig(2, 320, 240);
  auto frames = test::synthetic_frames(2, 320, 240, 5);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == 3) continue;  // frame 3 keeps its 16-bit content
    for (Image16& image : frames[f].images) {
      for (uint16_t& v : image.pixels()) v = static_cast<uint16_t>(v & 0xFF00u);
    }
  }
  const std::vector<InputFormat> formats = {InputFormat::Gray8, InputFormat::Gray8, InputFormat::Gray8,
                                            InputFormat::Gray16, InputFormat::Gray16};
  // One submit per frame (pre-recorded), and split in two for reprojection guesses (recorded anew).
  for (const MatchingGuess guess : {MatchingGuess::SamePixel, MatchingGuess::ReprojectAverageDepth}) {
    FrontendConfig config;
    config.matching_guess = guess;
    VulkanTuning wide;
    wide.narrow_8bit_input = false;
    VulkanFrontend copying(config, calib, gpu::test::test_context_options(), wide);
    VulkanFrontend narrowing(config, calib, gpu::test::test_context_options());
    const std::string name(matching_guess_name(guess));
    int points = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const FrameObservations expected = copying.process(frames[f]);
      const FrameObservations actual = narrowing.process(frames[f]);
      EXPECT_EQ(copying.last_input_format(), InputFormat::Gray16);
      EXPECT_EQ(narrowing.last_input_format(), formats[f]) << name << ", frame " << f;
      for (std::size_t cam = 0; cam < 2; ++cam) {
        ASSERT_EQ(actual.cams[cam].size(), expected.cams[cam].size()) << name << ", frame " << f;
        for (std::size_t i = 0; i < actual.cams[cam].size(); ++i) {
          EXPECT_EQ(actual.cams[cam][i].id, expected.cams[cam][i].id) << name << ", frame " << f;
          EXPECT_EQ(actual.cams[cam][i].px, expected.cams[cam][i].px) << name << ", frame " << f;
        }
        points += static_cast<int>(actual.cams[cam].size());
      }
    }
    EXPECT_GT(points, 100) << name;
    EXPECT_EQ(narrowing.validation_message_count(), 0);
  }
}

// The keep-warm submits its dispatch between frames (the frames here are 30 ms apart, its interval
// 2 ms) and changes nothing the frames give: same ids and positions as without it. Prepared at
// construction or at the first frame, the results are the same too.
TEST(VulkanFrontend, KeepWarmDispatchesBetweenFramesAndChangesNoResult) {
  VKVIO_REQUIRE_VULKAN();
  FrontendConfig config;
  const auto calib = test::pinhole_rig(2, 320, 240);
  const auto frames = test::synthetic_frames(2, 320, 240, 3);
  VulkanTuning lazy;
  lazy.prepare_at_construction = false;
  VulkanFrontend plain(config, calib, gpu::test::test_context_options(), lazy);
  config.vulkan_keep_warm = true;
  VulkanTuning light;  // a lighter dispatch: on lavapipe it runs on the same CPU cores as the test
  light.keep_warm.iterations = 64;
  VulkanFrontend warm(config, calib, gpu::test::test_context_options(), light);
  int points = 0;
  for (const FrameSet& frame : frames) {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    const FrameObservations expected = plain.process(frame);
    const FrameObservations actual = warm.process(frame);
    for (std::size_t cam = 0; cam < 2; ++cam) {
      ASSERT_EQ(actual.cams[cam].size(), expected.cams[cam].size()) << "frame " << frame.frame_index;
      for (std::size_t i = 0; i < actual.cams[cam].size(); ++i) {
        EXPECT_EQ(actual.cams[cam][i].id, expected.cams[cam][i].id);
        EXPECT_EQ(actual.cams[cam][i].px, expected.cams[cam][i].px);
      }
      points += static_cast<int>(actual.cams[cam].size());
    }
    EXPECT_GT(warm.last_gpu_times().dispatches, 0u);
  }
  EXPECT_GT(points, 50);
  EXPECT_GE(warm.keep_warm_dispatches(), 3u) << "at least one per gap";
  EXPECT_EQ(plain.keep_warm_dispatches(), 0u);
  EXPECT_EQ(warm.validation_message_count(), 0);
}

TEST(VulkanFrontend, WrongCameraCountIsAClearError) {
  VKVIO_REQUIRE_VULKAN();
  FrontendConfig config;
  VulkanFrontend frontend(config, test::pinhole_rig(2, 320, 240), gpu::test::test_context_options());
  const auto frames = test::synthetic_frames(3, 320, 240, 1);
  EXPECT_THROW(frontend.process(frames[0]), Error);
}

}  // namespace
}  // namespace vkvio::frontend::vulkan
