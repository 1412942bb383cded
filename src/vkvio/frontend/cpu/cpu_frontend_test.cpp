// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/cpu_frontend.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "vkvio/frontend/cpu/test_frames.hpp"
#include "vkvio/frontend/track_statistics.hpp"

namespace vkvio::frontend::cpu {
namespace {

struct RunResult {
  std::vector<FrameObservations> observations;
  TrackStatistics stats;
};

RunResult run(const FrontendConfig& config, const camera::Calibration& calib, const std::vector<FrameSet>& frames) {
  CpuFrontend frontend(config, calib);
  RunResult result;
  for (const FrameSet& frame : frames) {
    result.observations.push_back(frontend.process(frame));
    result.stats.add(result.observations.back());
  }
  return result;
}

double mean_of(const std::vector<int>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double median_of(const std::vector<int>& v) { return median(std::vector<double>(v.begin(), v.end())); }

/// Fraction of the first frame's cam0 ids that are still tracked in the last frame.
double first_frame_persistence(const std::vector<FrameObservations>& observations) {
  const auto& first = observations.front().cams[0];
  const auto& last = observations.back().cams[0];
  int kept = 0;
  for (const Keypoint& k : first) {
    kept += std::any_of(last.begin(), last.end(), [&](const Keypoint& l) { return l.id == k.id; });
  }
  return first.empty() ? 0 : static_cast<double>(kept) / static_cast<double>(first.size());
}

// Epipolar error and depth of every cam1 observation that cam0 also has.
void expect_plausible_stereo(const camera::Calibration& calib, const std::vector<FrameObservations>& observations,
                             float max_epipolar_error, double min_depth_m, double max_depth_m) {
  const RigGeometry rig(calib);
  const SE3d T_c0_c1 = rig.T_c0_ci(1);
  int pairs = 0, plausible = 0;
  for (const FrameObservations& obs : observations) {
    for (const Keypoint& k1 : obs.cams[1]) {
      const auto it =
          std::find_if(obs.cams[0].begin(), obs.cams[0].end(), [&](const Keypoint& k) { return k.id == k1.id; });
      if (it == obs.cams[0].end()) continue;
      ++pairs;
      const std::optional<float> error = rig.epipolar_error(it->px, 1, k1.px);
      ASSERT_TRUE(error.has_value());
      EXPECT_LE(*error, max_epipolar_error);
      // Midpoint triangulation in cam0: depth along f0 of the closest points of the two rays.
      Eigen::Vector3f f0f, f1f;
      ASSERT_TRUE(rig.camera(0).unproject(it->px, f0f));
      ASSERT_TRUE(rig.camera(1).unproject(k1.px, f1f));
      const Eigen::Vector3d f0 = f0f.cast<double>(), f1 = T_c0_c1.so3() * f1f.cast<double>();
      const Eigen::Vector3d t = T_c0_c1.translation();
      Eigen::Matrix2d A;
      A << f0.dot(f0), -f0.dot(f1), f0.dot(f1), -f1.dot(f1);
      const Eigen::Vector2d b(f0.dot(t), f1.dot(t));
      const Eigen::Vector2d s = A.colPivHouseholderQr().solve(b);
      plausible += s.x() > min_depth_m && s.x() < max_depth_m && s.y() > 0;
    }
  }
  std::printf("stereo: %d cam0-cam1 pairs, %d with depth in [%.1f, %.1f] m\n", pairs, plausible, min_depth_m,
              max_depth_m);
  ASSERT_GT(pairs, 100);
  EXPECT_GE(plausible, pairs * 9 / 10);
}

class CpuFrontendOnEuRoC : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    frames_ = new std::vector<FrameSet>(test::load_stereo(test::euroc_cam_dir(0), test::euroc_cam_dir(1), 1000));
  }
  static void TearDownTestSuite() {
    delete frames_;
    frames_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(frames_->size(), vkvio::test::kRealEurocFrames); }
  static std::vector<FrameSet>* frames_;
};
std::vector<FrameSet>* CpuFrontendOnEuRoC::frames_ = nullptr;

// Basalt on ../shared's 95 static frames (0-94; these 12 are 21-32 of them): 132 cam0 / 70 cam1
// points per frame, survival median 0.98. We measure on these 12: 132.0 / 71.3, survival 0.970,
// 0.84 of the first frame's points tracked to the last. Bounds: within ~15 % of Basalt's counts,
// survival at least 0.95, and since the camera stands still most first-frame tracks live through
// all frames. (The median track length over all tracks is short: cells with only weak corners get
// a new point nearly every frame.)
TEST_F(CpuFrontendOnEuRoC, TracksTheStaticSequenceLikeBasalt) {
  FrontendConfig config;  // = basalt_euroc_config.json
  const RunResult r = run(config, test::euroc_ds_calibration(), *frames_);
  const double cam0 = mean_of(r.stats.points_per_frame(0));
  const double cam1 = mean_of(r.stats.points_per_frame(1));
  const double survival0 = median(r.stats.survival(0));
  const double track_median = median_of(r.stats.track_lengths(0));
  const double persistence = first_frame_persistence(r.observations);
  std::printf(
      "EuRoC: cam0 %.1f, cam1 %.1f points per frame; cam0 survival median %.3f; median track length %.0f; "
      "%.2f of the first frame's points tracked to the end\n",
      cam0, cam1, survival0, track_median, persistence);
  EXPECT_GE(cam0, 112);
  EXPECT_LE(cam0, 170);
  EXPECT_GE(cam1, 55);
  EXPECT_GE(survival0, 0.95);
  EXPECT_GE(persistence, 0.6);
}

/// Pairs of camera-`cam` points closer than `radius_px`.
int close_pairs(const std::vector<Keypoint>& points, float radius_px) {
  int pairs = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) pairs += (points[i].px - points[j].px).norm() < radius_px;
  }
  return pairs;
}

// The static frames played 4 times in a row (as a looped long run): each time a cam0 track ends,
// cam0 re-detects the corner and its match lands on the cam1 track that outlived it. Basalt's rule
// (radius 0) keeps both, so cam1 collects duplicates; with the default radius cam1 has none and
// holds no more points at the end than after the first pass.
TEST_F(CpuFrontendOnEuRoC, StillCameraCollectsNoDuplicateTracksInCam1) {
  const auto run_passes = [&](float radius_px, std::vector<std::size_t>& cam1_after_pass) {
    FrontendConfig config;
    config.duplicate_track_radius_px = radius_px;
    CpuFrontend frontend(config, test::euroc_ds_calibration());
    FrameObservations last;
    const int64_t period_ns = frames_->back().t_ns - frames_->front().t_ns + 50'000'000;
    for (std::size_t pass = 0; pass < 4; ++pass) {
      for (const FrameSet& original : *frames_) {
        FrameSet frame = original;
        frame.t_ns += static_cast<int64_t>(pass) * period_ns;
        frame.frame_index += pass * frames_->size();
        last = frontend.process(frame);
      }
      cam1_after_pass.push_back(last.cams[1].size());
    }
    return close_pairs(last.cams[1], 1.0f);
  };
  std::vector<std::size_t> basalt_counts, counts;
  const int basalt_pairs = run_passes(0.0f, basalt_counts);
  const int pairs = run_passes(FrontendConfig{}.duplicate_track_radius_px, counts);
  std::printf("cam1 after each pass: Basalt's rule %zu %zu %zu %zu (%d pairs < 1 px), VkVIO %zu %zu %zu %zu (%d)\n",
              basalt_counts[0], basalt_counts[1], basalt_counts[2], basalt_counts[3], basalt_pairs, counts[0],
              counts[1], counts[2], counts[3], pairs);
  EXPECT_GE(basalt_pairs, 2);  // the mechanism is there to remove (3 pairs on these frames)
  EXPECT_EQ(pairs, 0);
  EXPECT_LE(counts[3], counts[0] + 3);  // a few cells' worth of noise, not a growth
}

TEST_F(CpuFrontendOnEuRoC, StereoMatchesSatisfyTheEpipolarConstraintAtPlausibleDepths) {
  FrontendConfig config;
  const RunResult r = run(config, test::euroc_ds_calibration(), *frames_);
  // The Vicon room: walls and floor within 0.3–15 m of the MAV.
  expect_plausible_stereo(test::euroc_ds_calibration(), r.observations, config.epipolar_error, 0.3, 15.0);
}

TEST_F(CpuFrontendOnEuRoC, OutputDoesNotDependOnTheNumberOfThreads) {
  const std::vector<FrameSet>& first = *frames_;
  FrontendConfig config;
  config.num_threads = 1;
  const RunResult single = run(config, test::euroc_ds_calibration(), first);
  for (int threads : {2, 0}) {
    config.num_threads = threads;
    const RunResult multi = run(config, test::euroc_ds_calibration(), first);
    ASSERT_EQ(single.observations.size(), multi.observations.size());
    for (std::size_t f = 0; f < single.observations.size(); ++f) {
      for (std::size_t cam = 0; cam < 2; ++cam) {
        const auto& a = single.observations[f].cams[cam];
        const auto& b = multi.observations[f].cams[cam];
        ASSERT_EQ(a.size(), b.size()) << "frame " << f << " cam " << cam << " threads " << threads;
        for (std::size_t i = 0; i < a.size(); ++i) {
          ASSERT_EQ(a[i].id, b[i].id);
          ASSERT_EQ(a[i].px, b[i].px);  // bit-identical
          ASSERT_EQ(a[i].score, b[i].score);
        }
      }
    }
  }
}

TEST_F(CpuFrontendOnEuRoC, IdsAreNewInCellOrderAndAscendingPerCamera) {
  FrontendConfig config;
  const std::vector<FrameSet> first(frames_->begin(), frames_->begin() + 3);
  const RunResult r = run(config, test::euroc_ds_calibration(), first);
  const CellGrid grid = make_cell_grid(752, 480, config.detection_grid_size_px);
  // First frame: ids 0.. in column-major cell order.
  const auto& cam0 = r.observations[0].cams[0];
  ASSERT_FALSE(cam0.empty());
  for (std::size_t i = 0; i < cam0.size(); ++i) {
    EXPECT_EQ(cam0[i].id, i);
    if (i > 0) {
      EXPECT_LT(grid.cell_of(cam0[i - 1].px), grid.cell_of(cam0[i].px));  // k = 1: one per cell
    }
  }
  for (const auto& obs : r.observations) {
    for (const auto& cam : obs.cams) {
      for (std::size_t i = 1; i < cam.size(); ++i) EXPECT_LT(cam[i - 1].id, cam[i].id);
    }
  }
}

TEST_F(CpuFrontendOnEuRoC, SeveralPointsPerCellWithoutDuplicates) {
  FrontendConfig config;
  config.detection_num_points_cell = 3;
  const std::vector<FrameSet> first(frames_->begin(), frames_->begin() + 1);
  const RunResult r = run(config, test::euroc_ds_calibration(), first);
  const auto& cam0 = r.observations[0].cams[0];
  const CellGrid grid = make_cell_grid(752, 480, config.detection_grid_size_px);
  std::vector<int> per_cell(static_cast<std::size_t>(grid.num_cells()), 0);
  std::set<std::pair<float, float>> positions;
  for (const Keypoint& k : cam0) {
    ++per_cell[static_cast<std::size_t>(grid.cell_of(k.px))];
    EXPECT_TRUE(positions.emplace(k.px.x(), k.px.y()).second) << "duplicate at " << k.px.transpose();
  }
  EXPECT_LE(*std::max_element(per_cell.begin(), per_cell.end()), 3);
  EXPECT_GT(cam0.size(), 2 * 112u);
}

TEST_F(CpuFrontendOnEuRoC, MasksAndSafeRadiusKeepDetectionsOut) {
  FrontendConfig config;
  config.masks = {{MaskRect{0, 0, 376, 480}}, {}};  // left half of cam0
  config.image_safe_radius_px = 200;
  const std::vector<FrameSet> first(frames_->begin(), frames_->begin() + 5);
  const RunResult r = run(config, test::euroc_ds_calibration(), first);
  ASSERT_FALSE(r.observations.back().cams[0].empty());
  for (const auto& obs : r.observations) {
    for (const Keypoint& k : obs.cams[0]) {
      EXPECT_GE(k.px.x(), 376.0f);
      EXPECT_LT((k.px - Eigen::Vector2f(376, 240)).norm(), 200.0f + 2.0f);  // tracks may drift a little
    }
  }
}

// An opposite-facing rig: cam1 looks backwards, so cam0 sees none of its cells and it
// must detect and track on its own; without non-overlap detection it gets (almost) nothing.
TEST_F(CpuFrontendOnEuRoC, OppositeFacingCameraDetectsAndTracksItsOwnPoints) {
  camera::Calibration calib = test::euroc_ds_calibration();
  calib.T_imu_cam[1] = calib.T_imu_cam[0] * SE3d(SO3d::exp(Eigen::Vector3d(0, M_PI, 0)), Eigen::Vector3d(0.1, 0, 0));
  const RigGeometry rig(calib);
  const CellGrid grid = make_cell_grid(752, 480, 50);
  const std::vector<uint8_t> seen = rig.cells_seen_by_cam0(1, grid, 2.0, 752, 480);
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 0);
  // The real stereo rig, by contrast, shares nearly every cell with cam0.
  const RigGeometry stereo(test::euroc_ds_calibration());
  const std::vector<uint8_t> stereo_seen = stereo.cells_seen_by_cam0(1, grid, 2.0, 752, 480);
  EXPECT_GE(std::count(stereo_seen.begin(), stereo_seen.end(), 1), grid.num_cells() * 8 / 10);

  const std::vector<FrameSet>& first = *frames_;
  FrontendConfig config;
  const RunResult on = run(config, calib, first);
  int own = 0;
  for (const Keypoint& k : on.observations.back().cams[1]) {
    own += std::none_of(on.observations.back().cams[0].begin(), on.observations.back().cams[0].end(),
                        [&](const Keypoint& k0) { return k0.id == k.id; });
  }
  const double survival1 = median(on.stats.survival(1));
  std::printf("backward cam1: %d points of its own, survival median %.3f\n", own, survival1);
  EXPECT_GE(own, 60);
  EXPECT_GE(survival1, 0.95);
  config.detection_nonoverlap = false;
  const RunResult off = run(config, calib, first);
  // Same-pixel matches into a camera looking the other way fail the epipolar check.
  EXPECT_LT(mean_of(off.stats.points_per_frame(1)), 20);
}

TEST(RigGeometry, CamerasAtTheSameCentreCompareRays) {
  camera::Calibration calib = test::kitti_calibration();
  calib.T_imu_cam[1] = SE3d();
  const RigGeometry rig(calib);
  EXPECT_NEAR(*rig.epipolar_error({600, 170}, 1, {600, 170}), 0.0f, 1e-6f);
  EXPECT_GT(*rig.epipolar_error({600, 170}, 1, {640, 170}), 0.04f);  // 40 px at f = 721: 3.2°
}

// Three cameras: cam2 is a copy of cam1 (same calibration and images), so every match cam0 → cam2
// must equal the match cam0 → cam1 bit for bit; ids stay unique across cameras.
TEST_F(CpuFrontendOnEuRoC, ThreeCamerasMatchCam0IntoEveryOtherCamera) {
  camera::Calibration calib = test::euroc_ds_calibration();
  calib.T_imu_cam.push_back(calib.T_imu_cam[1]);
  calib.cameras.push_back(calib.cameras[1]);
  calib.resolution.push_back(calib.resolution[1]);
  std::vector<FrameSet> frames(frames_->begin(), frames_->begin() + 10);
  for (FrameSet& f : frames) f.images.push_back(f.images[1]);
  FrontendConfig config;
  const RunResult r = run(config, calib, frames);
  for (const FrameObservations& obs : r.observations) {
    ASSERT_EQ(obs.cams.size(), 3u);
    std::map<KeypointId, Eigen::Vector2f> cam1;
    for (const Keypoint& k : obs.cams[1]) cam1[k.id] = k.px;
    int shared_with_cam0 = 0;
    for (const Keypoint& k : obs.cams[2]) {
      const bool in_cam0 =
          std::any_of(obs.cams[0].begin(), obs.cams[0].end(), [&](const Keypoint& k0) { return k0.id == k.id; });
      if (!in_cam0) continue;
      ++shared_with_cam0;
      ASSERT_TRUE(cam1.count(k.id)) << "id " << k.id;
      EXPECT_EQ(cam1[k.id], k.px);
    }
    EXPECT_GT(shared_with_cam0, 40);
  }
}

// The caller's predicted positions: a 70 px jump is beyond the pyramid's reach from
// the same pixel, but tracks from the prediction; the backward check starts from the result minus
// the predicted offset.
TEST_F(CpuFrontendOnEuRoC, PredictedPositionsCarryTracksAcrossLargeMotion) {
  constexpr int kShift = 70;
  auto shifted = [](const Image16& image) {
    Image16 out(image.width(), image.height(), 0);
    for (int y = 0; y < image.height(); ++y) {
      for (int x = kShift; x < image.width(); ++x) out(x, y) = image(x - kShift, y);
    }
    return out;
  };
  const FrameSet& first = (*frames_)[0];
  FrameSet second = first;
  second.frame_index = 1;
  for (Image16& image : second.images) image = shifted(image);
  FrontendConfig config;
  auto tracked_with = [&](bool predict) {
    CpuFrontend frontend(config, test::euroc_ds_calibration());
    const FrameObservations obs0 = frontend.process(first);
    KeypointsPerCamera predicted = obs0.cams;
    for (auto& cam : predicted) {
      for (Keypoint& k : cam) k.px.x() += kShift;
    }
    const FrameObservations obs1 = frontend.process(second, predict ? &predicted : nullptr);
    int ok = 0, candidates = 0;
    for (const Keypoint& k : obs0.cams[0]) {
      if (k.px.x() + kShift >= 730) continue;  // pushed out of the image
      ++candidates;
      const auto it =
          std::find_if(obs1.cams[0].begin(), obs1.cams[0].end(), [&](const Keypoint& k1) { return k1.id == k.id; });
      ok += it != obs1.cams[0].end() && (it->px - k.px - Eigen::Vector2f(kShift, 0)).norm() < 0.05f;
    }
    return static_cast<double>(ok) / std::max(candidates, 1);
  };
  const double with_prediction = tracked_with(true);
  const double without = tracked_with(false);
  std::printf("70 px jump: %.2f tracked with the prediction, %.2f without\n", with_prediction, without);
  EXPECT_GE(with_prediction, 0.9);
  EXPECT_LE(without, 0.3);
}

class CpuFrontendOnKitti : public ::testing::Test {
 protected:
  void SetUp() override { VKVIO_REQUIRE_REAL_KITTI(); }
};

// Basalt with basalt_kitti_config.json over all 108 frames: 527 cam0 / 251 cam1 points per frame,
// survival median 0.555 cam0, 0.785 cam1 (we measure 526.9 / 0.555 over 108 frames). The test
// runs the first 60 frames (506 / 247, 0.530 / 0.760) to stay fast. Bounds: counts within ~20 %,
// survival within ~0.1 of Basalt's.
TEST_F(CpuFrontendOnKitti, TracksTheDriveLikeBasalt) {
  FrontendConfig config;  // = basalt_kitti_config.json
  config.detection_grid_size_px = 30;
  config.pyramid_levels = 4;
  config.epipolar_error = 0.001f;
  config.detection_nonoverlap = false;  // upstream Basalt detects in cam0 only
  const std::vector<FrameSet> frames = test::load_stereo(test::kitti_cam_dir(0), test::kitti_cam_dir(1), 60);
  ASSERT_EQ(frames.size(), 60u);
  const RunResult r = run(config, test::kitti_calibration(), frames);
  const double cam0 = mean_of(r.stats.points_per_frame(0));
  const double cam1 = mean_of(r.stats.points_per_frame(1));
  const double survival0 = median(r.stats.survival(0));
  const double survival1 = median(r.stats.survival(1));
  const double track_median = median_of(r.stats.track_lengths(0));
  std::printf(
      "KITTI: cam0 %.1f, cam1 %.1f points per frame; survival median cam0 %.3f cam1 %.3f; median track "
      "length %.0f\n",
      cam0, cam1, survival0, survival1, track_median);
  EXPECT_GE(cam0, 420);
  EXPECT_LE(cam0, 640);
  EXPECT_GE(cam1, 200);
  EXPECT_LE(cam1, 310);
  EXPECT_GE(survival0, 0.45);
  EXPECT_LE(survival0, 0.70);
  EXPECT_GE(survival1, 0.65);
  expect_plausible_stereo(test::kitti_calibration(), r.observations, config.epipolar_error, 2.0, 200.0);
}

TEST(CpuFrontend, ConstantSaturatedAndTinyImagesGiveNoPointsAndNoError) {
  struct Case {
    int w, h;
    uint16_t value;
  };
  for (const Case& c : {Case{752, 480, 0}, Case{752, 480, 32768}, Case{752, 480, 65535}, Case{1, 1, 1000},
                        Case{5, 5, 1000}, Case{40, 30, 20000}, Case{60, 60, 65535}}) {
    FrontendConfig config;
    camera::Calibration calib = test::euroc_ds_calibration();
    calib.resolution.clear();  // these sizes are not the rig's
    CpuFrontend frontend(config, calib);
    for (int f = 0; f < 3; ++f) {
      FrameSet frame;
      frame.frame_index = static_cast<std::size_t>(f);
      frame.images = {Image16(c.w, c.h, c.value), Image16(c.w, c.h, c.value)};
      const FrameObservations obs = frontend.process(frame);
      EXPECT_TRUE(obs.cams[0].empty()) << c.w << "x" << c.h << " = " << c.value;
      EXPECT_TRUE(obs.cams[1].empty()) << c.w << "x" << c.h << " = " << c.value;
    }
  }
}

TEST(CpuFrontend, TinyTexturedImagesDoNotFail) {
  FrontendConfig config;
  camera::Calibration calib = test::euroc_ds_calibration();
  calib.resolution.clear();
  CpuFrontend frontend(config, calib);
  for (int f = 0; f < 3; ++f) {
    FrameSet frame;
    Image16 image(9, 7);
    for (int i = 0; i < 63; ++i) image.data()[i] = static_cast<uint16_t>((i * 7919 + f * 104729) % 65536);
    frame.images = {image, image};
    EXPECT_NO_THROW(frontend.process(frame));
  }
}

TEST(CpuFrontend, MissingImageSkipsTheFrameAndWrongCameraCountThrows) {
  FrontendConfig config;
  CpuFrontend frontend(config, test::euroc_ds_calibration());
  FrameSet frame;
  frame.images = {Image16(752, 480, 100), Image16()};
  EXPECT_TRUE(frontend.process(frame).cams[0].empty());
  frame.images = {Image16(752, 480, 100)};
  EXPECT_THROW(frontend.process(frame), Error);
  // Images that do not match the calibration's resolution (e.g. the wrong rig's file).
  CpuFrontend other(config, test::kitti_calibration());
  frame.images = {Image16(752, 480, 100), Image16(752, 480, 100)};
  try {
    other.process(frame);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1242x375"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vkvio::frontend::cpu
