// SPDX-License-Identifier: BSD-3-Clause
// The hall scene holds every EuRoC machine-hall trajectory the project renders: `vkvio simulate`
// refuses a trajectory whose cameras pass closer to an object than --clearance, and on f12b199
// MH_03's cameras flew through pillar b2 (0.06 m at 27.6 s), so the device's accuracy table had no
// MH_03 (issue 20). Checked here over the whole trajectory at the 20 Hz frame times, without
// rendering: MH_01 and MH_04 from data/trajectories, MH_03 from ../shared (skipped without it).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "test_data.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/sim/data_files.hpp"
#include "vkvio/sim/scene.hpp"
#include "vkvio/sim/trajectory.hpp"

namespace vkvio::sim {
namespace {

namespace fs = std::filesystem;

struct Closest {
  double clearance_m = std::numeric_limits<double>::infinity();
  std::string object;
  double t_s = 0;
};

/// The smallest distance of any EuRoC camera centre to any object of the hall, at 20 Hz.
Closest closest_approach(const fs::path& trajectory) {
  const Scene scene = load_scene(resolve_data_file("hall", "scenes"));
  const camera::Calibration calib = io::load_calibration(resolve_data_file("basalt_euroc_ds_calib.json", "calib"));
  const PoseSpline spline = spline_from_ground_truth(trajectory);
  Closest c;
  constexpr int64_t kFramePeriodNs = 50'000'000;
  for (int64_t t = spline.begin_ns(); t <= spline.end_ns(); t += kFramePeriodNs) {
    const SE3d T_world_imu = spline.evaluate(t).T_world_body;
    for (std::size_t cam = 0; cam < calib.num_cameras(); ++cam) {
      std::string nearest;
      const double d = scene.clearance_m((T_world_imu * calib.T_imu_cam[cam]).translation(), &nearest);
      if (d < c.clearance_m) c = {d, nearest, static_cast<double>(t - spline.begin_ns()) * 1e-9};
    }
  }
  return c;
}

TEST(HallClearance, TheRepositorysMachineHallTrajectoriesClearEveryObject) {
  // MH_01: 1.05 m (low_pallet_2); MH_04: 0.24 m (pillar_c1, hence its --clearance 0.2).
  const Closest mh01 = closest_approach(resolve_data_file("MH01_body.csv", "trajectories"));
  EXPECT_GT(mh01.clearance_m, 0.25) << mh01.object << " at " << mh01.t_s << " s";
  const Closest mh04 = closest_approach(resolve_data_file("MH04_body.csv", "trajectories"));
  EXPECT_GT(mh04.clearance_m, 0.2) << mh04.object << " at " << mh04.t_s << " s";
  EXPECT_EQ(mh04.object, "pillar_c1");
}

TEST(HallClearance, SharedMh03ClearsPillarB2) {
  VKVIO_REQUIRE_SHARED("euroc_gt_body/MH03_body.csv", "the EuRoC MH_03 ground truth");
  const Closest mh03 = closest_approach(test::shared_data_dir() / "euroc_gt_body" / "MH03_body.csv");
  // 0.67 m from pillar_b2 since it moved to (7, 5.7); 0.06 m before.
  EXPECT_GT(mh03.clearance_m, 0.25) << mh03.object << " at " << mh03.t_s << " s";
}

}  // namespace
}  // namespace vkvio::sim
