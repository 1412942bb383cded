// SPDX-License-Identifier: BSD-3-Clause
// The CPU frontend on N-camera rigs, on short renders made in the test's set-up by the
// in-project simulator (`vkvio simulate`, cached in the build folder): the 4-camera HP Reverb G2 (2 front, 2 side
// cameras) and the Hilti rig's cameras 3 and 4, which face opposite ways (no overlap at all).
// Every camera must get keypoints and keep tracks; a camera whose images go black for a stretch
// gets no points there, gets them back afterwards, and the other cameras do not notice.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rig_render.hpp"
#include "test_data.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/frontend/cpu/cpu_frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/track_statistics.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 12;  // rendered with --max-frames 12 --ss 1: a few seconds of CPU per rig

struct RigRun {
  camera::Calibration calib;
  frontend::FrontendConfig config;
  std::vector<FrameSet> frames;
};

RigRun load_rig(const fs::path& sequence, const std::string& config_name) {
  RigRun run;
  run.calib = io::load_calibration(sequence / "calib.json");
  run.config = frontend::load_frontend_config(fs::path(VKVIO_SOURCE_DIR) / "data" / "config" / (config_name + ".json"));
  run.config.num_threads = 2;
  const auto reader = io::open_dataset(sequence);
  for (std::size_t i = 0; i < reader->frame_timestamps_ns().size(); ++i) run.frames.push_back(reader->load_frame(i));
  return run;
}

std::vector<FrameObservations> track(const RigRun& run, const std::vector<FrameSet>& frames) {
  frontend::cpu::CpuFrontend frontend(run.config, run.calib);
  std::vector<FrameObservations> out;
  for (const FrameSet& frame : frames) out.push_back(frontend.process(frame));
  return out;
}

/// Per camera: the smallest point count over the frames, the median frame-to-frame survival, and
/// the number of tracks seen in every frame (alive for the whole sequence).
struct CameraCounts {
  int min_points = 0;
  int mean_points = 0;
  double median_survival = 0;
  int full_length_tracks = 0;
};

std::vector<CameraCounts> count(const std::vector<FrameObservations>& observations) {
  frontend::TrackStatistics stats;
  for (const FrameObservations& o : observations) stats.add(o);
  std::vector<CameraCounts> counts(stats.num_cameras());
  for (std::size_t cam = 0; cam < stats.num_cameras(); ++cam) {
    const std::vector<int> points = stats.points_per_frame(cam);
    counts[cam].min_points = *std::min_element(points.begin(), points.end());
    long sum = 0;
    for (int p : points) sum += p;
    counts[cam].mean_points = static_cast<int>(sum / static_cast<long>(points.size()));
    counts[cam].median_survival = frontend::median(stats.survival(cam));
    for (int length : stats.track_lengths(cam)) {
      if (length >= static_cast<int>(observations.size())) ++counts[cam].full_length_tracks;
    }
  }
  return counts;
}

/// The sorted pixel positions of one camera in one frame (ids differ between runs whose other
/// cameras detect differently, positions must not).
std::vector<std::pair<float, float>> positions(const FrameObservations& o, std::size_t cam) {
  std::vector<std::pair<float, float>> p;
  for (const Keypoint& kp : o.cams[cam]) p.emplace_back(kp.px.x(), kp.px.y());
  std::sort(p.begin(), p.end());
  return p;
}

struct RigCase {
  std::string rig;     ///< rig_render.hpp recipe and data/config name
  std::string window;  ///< trajectory window "S,E" (seconds after its first sample)
  std::size_t num_cameras;
  int min_points_per_frame;  ///< every camera, every frame
  double min_median_survival;
  int min_full_length_tracks;
};

void PrintTo(const RigCase& c, std::ostream* os) { *os << c.rig; }

class MultiCameraFrontendTest : public ::testing::TestWithParam<RigCase> {
 protected:
  void SetUp() override {
    std::string why;
    sequence_ = test::render_rig(GetParam().rig, GetParam().window, kFrames, why);
    ASSERT_FALSE(sequence_.empty()) << why;
    run_ = load_rig(sequence_, GetParam().rig);
    ASSERT_EQ(run_.calib.num_cameras(), GetParam().num_cameras);
    ASSERT_EQ(run_.frames.size(), static_cast<std::size_t>(kFrames));
  }
  fs::path sequence_;
  RigRun run_;
};

TEST_P(MultiCameraFrontendTest, EveryCameraGetsKeypointsAndTracks) {
  const RigCase& c = GetParam();
  const std::vector<CameraCounts> counts = count(track(run_, run_.frames));
  ASSERT_EQ(counts.size(), c.num_cameras);
  for (std::size_t cam = 0; cam < counts.size(); ++cam) {
    const CameraCounts& k = counts[cam];
    std::cout << fmt::format(
        "{} cam{}: points per frame min {} mean {}, median survival {:.3f}, {} tracks over all "
        "{} frames\n",
        c.rig, cam, k.min_points, k.mean_points, k.median_survival, k.full_length_tracks, kFrames);
    EXPECT_GE(k.min_points, c.min_points_per_frame) << "camera " << cam;
    EXPECT_GE(k.median_survival, c.min_median_survival) << "camera " << cam;
    EXPECT_GE(k.full_length_tracks, c.min_full_length_tracks) << "camera " << cam;
  }
}

TEST_P(MultiCameraFrontendTest, BlackCameraGivesNoPointsAndDoesNotDisturbTheOthers) {
  const RigCase& c = GetParam();
  constexpr std::size_t kFirstBlack = 3, kLastBlack = 8;
  const std::vector<FrameObservations> clean = track(run_, run_.frames);
  for (std::size_t black = 0; black < c.num_cameras; ++black) {
    SCOPED_TRACE(fmt::format("{}: camera {} black in frames {}..{}", c.rig, black, kFirstBlack, kLastBlack));
    std::vector<FrameSet> frames = run_.frames;
    for (std::size_t f = kFirstBlack; f <= kLastBlack; ++f) {
      Image16& image = frames[f].images[black];
      image = Image16(image.width(), image.height(), 0);
    }
    const std::vector<FrameObservations> dark = track(run_, frames);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      for (std::size_t cam = 0; cam < c.num_cameras; ++cam) {
        if (cam == black && f >= kFirstBlack && f <= kLastBlack) {
          EXPECT_TRUE(dark[f].cams[cam].empty()) << "frame " << f << ": " << dark[f].cams[cam].size() << " points";
        } else if (f < kFirstBlack || (black != 0 && cam != black)) {
          // Each camera's points come from its own images and cam0's points only: the same
          // positions as without the black stretch.
          EXPECT_EQ(positions(dark[f], cam), positions(clean[f], cam)) << "frame " << f << " camera " << cam;
        } else if (cam != black) {
          // cam0 black: no new cam0 points to match, but every other camera keeps tracking.
          EXPECT_GE(static_cast<int>(dark[f].cams[cam].size()), c.min_points_per_frame / 2)
              << "frame " << f << " camera " << cam;
        }
      }
    }
    // After the stretch the camera has points again from the first frame on: cam0 and the side
    // cameras detect in their own cells; a camera overlapping cam0 gets matches of new cam0
    // points and detects in the cells cam0 does not see.
    for (std::size_t f = kLastBlack + 1; f < frames.size(); ++f) {
      EXPECT_GT(dark[f].cams[black].size(), 0u) << "frame " << f;
    }
  }
}

// Bounds at about half of what was measured (docs/rigs.md): Reverb G2 (V201 9-10 s) 79-108 points
// per camera per frame at least, 73-89 full-length tracks; Hilti 3,4 (V101 8-9 s): 140 points at
// least, 99-105 full-length tracks; median survival 0.96-0.99.
INSTANTIATE_TEST_SUITE_P(Rigs, MultiCameraFrontendTest,
                         ::testing::Values(RigCase{"reverbg2", "9,10", 4, 40, 0.8, 40},
                                           RigCase{"hilti_opposite", "8,9", 2, 60, 0.8, 60}),
                         [](const ::testing::TestParamInfo<RigCase>& param_info) { return param_info.param.rig; });

}  // namespace
}  // namespace vkvio
