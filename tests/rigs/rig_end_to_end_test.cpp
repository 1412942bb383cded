// SPDX-License-Identifier: BSD-3-Clause
// `vkvio run` end to end on multi-camera rigs, on short renders of the in-project simulator
// (`vkvio simulate`, cached in the build tree): the 4-camera HP Reverb G2, the Hilti rig's
// opposite-facing cameras 3 and 4 (no overlap: every landmark is triangulated over time), and the
// Reverb G2 with one camera black for 2 s. Every camera must contribute observations to the
// backend (summary.json extra.cameras), and the trajectory must stay within an ATE bound.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rig_render.hpp"
#include "test_data.hpp"
#include "vkvio/core/image.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

// Reverb G2 on V201 1-6 s: 2 s still (the static initialisation), then 3 s of motion; 100 frames
// of 4 × 640×480. Measured ATE 0.0006 m (CPU and Vulkan frontend; 0.0012 m on the renders of
// ../shared/tools/semisynth that these tests used before). The front pair overlaps, so
// this is stereo VIO with two extra cameras and an IMU that agrees exactly with the images: a
// broken camera model, extrinsic or host camera shows up as centimetres to metres. 2 cm (as
// tests/end_to_end) leaves room for other machines' rounding.
constexpr const char* kReverbWindow = "1,6";
constexpr double kReverbAteBoundM = 0.02;
// Hilti cameras 3 and 4 on V101 3-8 s: 1 s still, then 4 s of motion. Measured ATE 0.022 m (0.010 m
// on semisynth's photo-textured renders). No
// camera overlaps another, so nothing can be triangulated while the rig stands still and the
// estimate rests on the IMU alone until motion gives parallax (with Basalt's one-sample initial
// attitude the 8 s window that starts with 3 s still drifted to ATE 0.084 m, docs/rigs.md); bound
// 5 cm = 2.3× the measurement (5× semisynth's).
constexpr const char* kHiltiWindow = "3,8";
constexpr double kHiltiAteBoundM = 0.05;
constexpr int kFrames = 100;

struct RunOutput {
  int exit_code = -1;
  std::string output;
  fs::path dir;
  nlohmann::json summary;
};

fs::path work_dir() { return test::rig_render_cache_dir() / "e2e_runs"; }

RunOutput run_vkvio(const fs::path& dataset, const std::string& config, const std::string& name,
                    const std::string& extra_args = "--frontend cpu") {
  RunOutput r;
  r.dir = work_dir() / name;
  fs::remove_all(r.dir);
  fs::create_directories(work_dir());
  const fs::path log = r.dir.string() + ".log";
  const std::string command =
      fmt::format("'{}' run '{}' --calib '{}' --config '{}' --sync --threads 2 {} --out '{}' > '{}' 2>&1",
                  VKVIO_APP_PATH, dataset.string(), (dataset / "calib.json").string(),
                  (fs::path(VKVIO_SOURCE_DIR) / "data" / "config" / (config + ".json")).string(), extra_args,
                  r.dir.string(), log.string());
  const int status = std::system(command.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = test::read_text_file(log);
  if (fs::exists(r.dir / "summary.json"))
    r.summary = nlohmann::json::parse(test::read_text_file(r.dir / "summary.json"));
  return r;
}

#define VKVIO_REQUIRE_RIG_RENDER(var, rig, window)                        \
  std::string why_##var;                                                  \
  const fs::path var = test::render_rig(rig, window, kFrames, why_##var); \
  ASSERT_FALSE(var.empty()) << why_##var

double ate_of(const RunOutput& r) {
  EXPECT_TRUE(r.summary["ate_rmse_m"].is_number()) << r.summary.dump(2);
  return r.summary["ate_rmse_m"].is_number() ? r.summary["ate_rmse_m"].get<double>() : 1e9;
}

/// Every frame has a pose, and every camera gave the backend observations and hosts landmarks.
void expect_all_cameras_contribute(const RunOutput& r, std::size_t num_cameras) {
  const nlohmann::json& extra = r.summary["extra"];
  EXPECT_EQ(extra["frames_pushed"].get<int>(), kFrames);
  EXPECT_EQ(extra["poses"].get<int>(), kFrames);  // the first is the static initialisation
  ASSERT_EQ(extra["cameras"].size(), num_cameras);
  for (std::size_t c = 0; c < num_cameras; ++c) {
    const nlohmann::json& cam = extra["cameras"][c];
    std::printf("  cam%zu: %.0f frontend points, %.0f window observations, %.0f hosted landmarks (means)\n", c,
                cam["frontend_points_mean"].get<double>(), cam["window_observations_mean"].get<double>(),
                cam["hosted_landmarks_mean"].get<double>());
    // Measured ≥ 120 points, ≥ 375 observations and ≥ 14 hosted landmarks per camera (the Reverb
    // G2's cam1 hosts few: its points are mostly cam0's matched); half of that is a rig where a
    // camera contributes, 0 one where it does not.
    EXPECT_GT(cam["frontend_points_mean"].get<double>(), 60.0) << "camera " << c;
    EXPECT_GT(cam["window_observations_mean"].get<double>(), 150.0) << "camera " << c;
    EXPECT_GT(cam["hosted_landmarks_mean"].get<double>(), 5.0) << "camera " << c;
  }
}

/// The Reverb G2 window with one frontend; skips when the build or the machine has no Vulkan.
void expect_reverb_g2_runs(const fs::path& seq, const std::string& frontend) {
  const RunOutput r = run_vkvio(seq, "reverbg2", "reverbg2_" + frontend, "--frontend " + frontend);
  if (frontend != "cpu" && r.exit_code != 0 &&
      (r.output.find("no Vulkan frontend") != std::string::npos ||
       (r.output.find("Vulkan") != std::string::npos && r.output.find("device") != std::string::npos))) {
    GTEST_SKIP() << "no Vulkan frontend or device here: " << r.output;
  }
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double ate = ate_of(r);
  std::printf("Reverb G2 (4 cameras), %s frontend: ATE %.4f m over %d frames\n", frontend.c_str(), ate, kFrames);
  expect_all_cameras_contribute(r, 4);
  EXPECT_LT(ate, kReverbAteBoundM);
}

TEST(RigEndToEnd, ReverbG2FourCamerasRunWithEveryCameraContributing) {
  VKVIO_REQUIRE_RIG_RENDER(seq, "reverbg2", kReverbWindow);
  expect_reverb_g2_runs(seq, "cpu");
}

TEST(RigEndToEnd, ReverbG2WithTheVulkanFrontendOnLavapipe) {
  VKVIO_REQUIRE_RIG_RENDER(seq, "reverbg2", kReverbWindow);
  expect_reverb_g2_runs(seq, "vulkan");
}

TEST(RigEndToEnd, HiltiOppositePairInitialisesAndTracksWithBothCameras) {
  VKVIO_REQUIRE_RIG_RENDER(seq, "hilti_opposite", kHiltiWindow);
  const RunOutput r = run_vkvio(seq, "hilti_opposite", "hilti_opposite_cpu");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double ate = ate_of(r);
  std::printf("Hilti cameras 3+4 (opposite), CPU frontend: ATE %.4f m, RTE %.4f m over %d frames\n", ate,
              r.summary["rte_rmse_m"].get<double>(), kFrames);
  expect_all_cameras_contribute(r, 2);
  EXPECT_LT(ate, kHiltiAteBoundM);
}

/// The frames' PNG names of camera `cam`, in time order.
std::vector<fs::path> frame_pngs(const fs::path& dataset, int cam) {
  std::vector<fs::path> names;
  for (const auto& entry : fs::directory_iterator(dataset / "mav0" / fmt::format("cam{}", cam) / "data")) {
    if (entry.path().extension() == ".png") names.push_back(entry.path());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RigEndToEnd, ACameraBlackForTwoSecondsDoesNotBreakTrackingInTheOthers) {
  VKVIO_REQUIRE_RIG_RENDER(seq, "reverbg2", kReverbWindow);
  // A copy whose files are hard links, with camera 0 (the one Basalt's keyframe rule looks at)
  // black in frames 40-79: 2 s at 20 Hz, in the moving part of the window.
  const fs::path copy = work_dir() / "reverbg2_cam0_black";
  fs::remove_all(copy);
  fs::create_directories(copy.parent_path());
  fs::copy(seq, copy, fs::copy_options::recursive | fs::copy_options::create_hard_links);
  constexpr int kCam = 0, kFirstBlack = 40, kLastBlack = 79;
  const std::vector<fs::path> pngs = frame_pngs(copy, kCam);
  ASSERT_EQ(pngs.size(), static_cast<std::size_t>(kFrames));
  for (int i = kFirstBlack; i <= kLastBlack; ++i) {
    fs::remove(pngs[static_cast<std::size_t>(i)]);  // break the hard link
    io::write_png(pngs[static_cast<std::size_t>(i)], Image8(640, 480, 0));
  }

  const RunOutput r = run_vkvio(copy, "reverbg2", "reverbg2_cam0_black_cpu");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double ate = ate_of(r);
  std::printf("Reverb G2, camera 0 black in frames %d-%d: ATE %.4f m over %d frames\n", kFirstBlack, kLastBlack, ate,
              kFrames);
  const nlohmann::json& extra = r.summary["extra"];
  EXPECT_EQ(extra["poses"].get<int>(), kFrames);
  // frames.csv's tracked_points is camera 0's: none in the black frames, points again right after.
  std::vector<long> cam0_points;
  {
    std::istringstream lines(test::read_text_file(r.dir / "frames.csv"));
    std::string line;
    std::getline(lines, line);  // header
    while (std::getline(lines, line)) {
      std::istringstream fields(line);
      std::string field;
      for (int column = 0; column <= 8 && std::getline(fields, field, ','); ++column) {
        if (column == 8) cam0_points.push_back(std::stol(field));
      }
    }
  }
  ASSERT_EQ(cam0_points.size(), static_cast<std::size_t>(kFrames));
  for (int i = kFirstBlack; i <= kLastBlack; ++i)
    EXPECT_EQ(cam0_points[static_cast<std::size_t>(i)], 0) << "frame " << i;
  EXPECT_GT(cam0_points[kLastBlack + 1], 50) << "camera 0 detects again after the black frames";
  const nlohmann::json& cams = extra["cameras"];
  ASSERT_EQ(cams.size(), 4u);
  for (std::size_t c = 1; c < 4; ++c) {
    EXPECT_GT(cams[c]["window_observations_mean"].get<double>(), 150.0) << "camera " << c;
  }
  EXPECT_LT(ate, kReverbAteBoundM);
}

}  // namespace
}  // namespace vkvio
