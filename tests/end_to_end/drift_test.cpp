// SPDX-License-Identifier: BSD-3-Clause
// Long-span drift on a difficult machine-hall window (issue 20, docs/accuracy.md): 20 s of MH_04
// (56-76 s after its first sample: the fastest part, up to 2.7 m/s, where both VkVIO and Basalt
// pick up their largest yaw error of the whole sequence), rendered by `vkvio simulate`, through
// `vkvio run --sync` with the CPU frontend and Basalt's EuRoC config. After a 1 s start transient
// the estimate is aligned to the ground truth on 2 s by yaw and translation only (what VIO cannot
// observe), and what grows afterwards is bounded: the yaw error, the position drift and the ATE.
// Bounds: the values measured on 2026-12-22 (docs/accuracy.md) times ~1.5.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "rig_render.hpp"
#include "run_command.hpp"
#include "test_data.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

// Measured 2026-12-22 on the 2-core machine (commit 9cb03b6's estimator): yaw error max 0.177 deg,
// position drift max 0.097 m, ATE 0.0185 m (Basalt on the same render: 0.141 deg, 0.069 m,
// 0.0176 m); the bounds are those times ~1.5. With the midpoint IMU integration (the default
// since): 0.209 deg, 0.105 m, ATE 0.0179 m (the start in motion dominates this window's yaw;
// docs/accuracy.md), still inside the bounds, which stay.
constexpr double kYawBoundDeg = 0.27;
constexpr double kPosBoundM = 0.15;
constexpr double kAteBoundM = 0.028;
/// The window starts in motion and both systems start from zero velocity: their first second is a
/// start transient (decimetres off for a few frames), not drift.
constexpr double kSkipS = 1.0;

struct DriftFigures {
  double yaw_err_max_deg = 0;
  double yaw_err_end_deg = 0;
  double pos_drift_max_m = 0;
  std::size_t poses = 0;
};

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// Nearest ground-truth pose within 5 ms of each estimate after the first `skip_s` seconds; yaw +
/// translation alignment on the next `align_s` seconds (yaw from the horizontal positions), then
/// the world-frame yaw error and the position error of every pose (tools/drift_analysis.py --skip-s).
DriftFigures drift_against(const io::Trajectory& est, const io::Trajectory& gt, double skip_s, double align_s) {
  std::vector<Eigen::Vector3d> pe, pg;
  std::vector<Eigen::Matrix3d> Re, Rg;
  std::vector<double> t_s;
  for (const io::StampedPose& e : est.poses) {
    const double t_rel_s = static_cast<double>(e.t_ns - est.poses.front().t_ns) * 1e-9;
    if (t_rel_s < skip_s) continue;
    const auto it = std::lower_bound(gt.poses.begin(), gt.poses.end(), e.t_ns,
                                     [](const io::StampedPose& g, int64_t t) { return g.t_ns < t; });
    const io::StampedPose* best = nullptr;
    for (auto c : {it, it == gt.poses.begin() ? it : std::prev(it)}) {
      if (c == gt.poses.end()) continue;
      if (best == nullptr || std::llabs(c->t_ns - e.t_ns) < std::llabs(best->t_ns - e.t_ns)) best = &*c;
    }
    if (best == nullptr || std::llabs(best->t_ns - e.t_ns) > 5'000'000) continue;
    t_s.push_back(t_rel_s);
    pe.push_back(e.T_world_body.translation());
    Re.push_back(e.T_world_body.so3().matrix());
    pg.push_back(best->T_world_body.translation());
    Rg.push_back(best->T_world_body.so3().matrix());
  }
  DriftFigures f;
  f.poses = pe.size();
  if (pe.size() < 2) return f;
  std::size_t n_align = 0;
  while (n_align < t_s.size() && t_s[n_align] - t_s.front() <= align_s) ++n_align;
  n_align = std::clamp<std::size_t>(n_align, 2, pe.size());
  Eigen::Vector3d me = Eigen::Vector3d::Zero(), mg = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n_align; ++i) {
    me += pe[i];
    mg += pg[i];
  }
  me /= static_cast<double>(n_align);
  mg /= static_cast<double>(n_align);
  double s = 0, c = 0;
  for (std::size_t i = 0; i < n_align; ++i) {
    const Eigen::Vector3d a = pe[i] - me, b = pg[i] - mg;
    s += a.x() * b.y() - a.y() * b.x();
    c += a.x() * b.x() + a.y() * b.y();
  }
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(std::atan2(s, c), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t = mg - Rz * me;
  for (std::size_t i = 0; i < pe.size(); ++i) {
    const double yaw_deg = yaw_of(Rz * Re[i] * Rg[i].transpose()) * 180.0 / std::numbers::pi;
    f.yaw_err_max_deg = std::max(f.yaw_err_max_deg, std::abs(yaw_deg));
    f.yaw_err_end_deg = yaw_deg;
    f.pos_drift_max_m = std::max(f.pos_drift_max_m, (Rz * pe[i] + t - pg[i]).norm());
  }
  return f;
}

TEST(Drift, DifficultMachineHallWindowStaysWithinTheMeasuredBounds) {
  std::string why;
  const fs::path seq = test::render_rig("euroc_mh04", "56,76", 400, why);
  ASSERT_FALSE(seq.empty()) << why;
  const fs::path out = test::make_temp_dir("drift_mh04");
  const std::string command =
      fmt::format("'{}' run '{}' --calib '{}' --config '{}' --frontend cpu --sync --out '{}'", VKVIO_APP_PATH,
                  seq.string(), (seq / "calib.json").string(),
                  (fs::path(VKVIO_SOURCE_DIR) / "data" / "config" / "upstream" / "basalt_euroc_config.json").string(),
                  (out / "run").string());
  const auto [status, output] = test::run_capture(command);
  ASSERT_EQ(status, 0) << output;

  const io::Trajectory est = io::read_trajectory(out / "run" / "trajectory.csv", io::TrajectoryFormat::Euroc);
  const io::Trajectory gt =
      io::read_trajectory(seq / "mav0" / "state_groundtruth_estimate0" / "data.csv", io::TrajectoryFormat::Euroc);
  const DriftFigures f = drift_against(est, gt, kSkipS, 2.0);
  std::ifstream summary_in(out / "run" / "summary.json");
  const double ate_m = nlohmann::json::parse(summary_in)["ate_rmse_m"].get<double>();
  std::printf("  MH_04 56-76 s: %zu poses, yaw error max %.3f deg (end %+.3f), position drift max %.3f m, ATE %.4f m\n",
              f.poses, f.yaw_err_max_deg, f.yaw_err_end_deg, f.pos_drift_max_m, ate_m);
  EXPECT_GE(f.poses, 370u);
  EXPECT_LT(f.yaw_err_max_deg, kYawBoundDeg);
  EXPECT_LT(f.pos_drift_max_m, kPosBoundM);
  EXPECT_LT(ate_m, kAteBoundM);
  fs::remove_all(out);
}

}  // namespace
}  // namespace vkvio
