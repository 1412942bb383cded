// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Time warp of a still start: 0 until `still`, then a C2 ease (the integral of the quintic
/// smoothstep) over `ramp`, then unit speed. Its derivative is 0 at the start of the ramp.
double warped_time(double t, double still, double ramp) {
  if (t <= still) return 0.0;
  if (ramp <= 0.0) return t - still;
  const double x = (t - still) / ramp;
  if (x >= 1.0) return ramp * 0.5 + (t - still - ramp);
  return ramp * (x * x * x * x * (x * (x - 3.0) + 2.5));
}

/// Yaw (about z), pitch (about y) and roll (about x) of the head, x forward, z up.
SO3d head_rotation(double yaw, double pitch, double roll) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return SO3d(q);
}

/// The head pose at motion time τ (seconds of motion), about centre c with radius r.
SE3d head_pose(ProceduralMotion motion, double tau, const Eigen::Vector3d& c, double r) {
  switch (motion) {
    case ProceduralMotion::FigureEight: {
      // A lemniscate-like Lissajous 2:1 curve, 24 s per loop at radius 1.5 m, with the head
      // looking along the way, bobbing in height, pitching and rolling a little (IMU excitation).
      const double w = 2.0 * kPi / 24.0;
      const Eigen::Vector3d p =
          c + Eigen::Vector3d(r * std::sin(w * tau), 0.5 * r * std::sin(2 * w * tau), 0.25 * std::sin(3 * w * tau));
      const double vx = r * w * std::cos(w * tau), vy = r * w * std::cos(2 * w * tau);
      const double yaw = std::atan2(vy, vx) + 0.35 * std::sin(0.9 * tau);
      return SE3d(head_rotation(yaw, 0.12 * std::sin(0.7 * tau), 0.10 * std::sin(1.1 * tau + 0.4)), p);
    }
    case ProceduralMotion::Walk: {
      // Walking an ellipse at ~1.1 m/s; the head bobs at the step rate (2 Hz), sways at the
      // stride rate (1 Hz) and looks around (±25° yaw, ±8° pitch).
      const double rx = r, ry = 0.7 * r;
      const double w = 1.1 / (0.5 * (rx + ry));
      const double th = w * tau;
      const Eigen::Vector3d p =
          c + Eigen::Vector3d(rx * std::cos(th), ry * std::sin(th), 0.03 * std::sin(2 * kPi * 2.0 * tau)) +
          0.02 * std::sin(2 * kPi * 1.0 * tau) * Eigen::Vector3d(std::cos(th), std::sin(th), 0);
      const double heading = std::atan2(ry * std::cos(th), -rx * std::sin(th));
      const double yaw = heading + 0.45 * std::sin(2 * kPi * 0.2 * tau);
      return SE3d(head_rotation(yaw, 0.14 * std::sin(2 * kPi * 0.13 * tau), 0.03 * std::sin(2 * kPi * 1.0 * tau)), p);
    }
    case ProceduralMotion::Drive: {
      // A car on a rounded loop at 2.5-4.5 m/s (speeding up and braking), yaw along the road,
      // small suspension pitch and roll, camera height fixed.
      const double rx = r, ry = 0.6 * r;
      const double w = 3.5 / (0.5 * (rx + ry));
      const double th = w * tau + 0.25 * std::sin(0.5 * w * tau);
      const double dth = w + 0.125 * w * std::cos(0.5 * w * tau);
      const Eigen::Vector3d p = c + Eigen::Vector3d(rx * std::cos(th), ry * std::sin(th), 0.0);
      const double heading = std::atan2(ry * std::cos(th) * dth, -rx * std::sin(th) * dth);
      return SE3d(head_rotation(heading, 0.015 * std::sin(2 * kPi * 0.7 * tau), 0.02 * std::sin(2 * kPi * 0.4 * tau)),
                  p);
    }
  }
  return SE3d();
}

}  // namespace

ProceduralMotion procedural_motion_from_name(std::string_view name) {
  if (name == "figure8") return ProceduralMotion::FigureEight;
  if (name == "walk") return ProceduralMotion::Walk;
  if (name == "drive") return ProceduralMotion::Drive;
  throw make_error("unknown trajectory '{}' (figure8, walk, drive, or a ground-truth CSV file)", name);
}

std::string_view procedural_motion_name(ProceduralMotion motion) {
  switch (motion) {
    case ProceduralMotion::FigureEight: return "figure8";
    case ProceduralMotion::Walk: return "walk";
    case ProceduralMotion::Drive: return "drive";
  }
  return "?";
}

PoseSpline spline_from_ground_truth(const std::filesystem::path& path) {
  const io::Trajectory trajectory = io::read_trajectory(path);
  const auto& poses = trajectory.poses;
  if (poses.size() < 8)
    throw make_error("{}: has {} poses, a trajectory needs at least 8", path.string(), poses.size());
  std::vector<int64_t> steps;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const int64_t dt = poses[i].t_ns - poses[i - 1].t_ns;
    if (dt <= 0) {
      throw make_error("{}: pose {} (t = {} ns) is not after the previous one", path.string(), i + 1, poses[i].t_ns);
    }
    steps.push_back(dt);
  }
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const int64_t dt_ns = steps[steps.size() / 2];
  // Uniform knots: linear position and slerp between the two samples around each knot time.
  std::vector<SE3d> control;
  const int64_t t0 = poses.front().t_ns;
  std::size_t j = 0;
  for (int64_t t = t0; t <= poses.back().t_ns; t += dt_ns) {
    while (j + 1 < poses.size() && poses[j + 1].t_ns <= t) ++j;
    if (j + 1 >= poses.size()) {
      control.push_back(poses.back().T_world_body);
      break;
    }
    const double f = static_cast<double>(t - poses[j].t_ns) / static_cast<double>(poses[j + 1].t_ns - poses[j].t_ns);
    const SE3d& a = poses[j].T_world_body;
    const SE3d& b = poses[j + 1].T_world_body;
    const SO3d R = a.so3() * SO3d::exp(f * (a.so3().inverse() * b.so3()).log());
    control.emplace_back(R, (1 - f) * a.translation() + f * b.translation());
  }
  return PoseSpline(t0, dt_ns, std::move(control));
}

SE3d head_mount(const camera::Calibration& calibration) {
  if (calibration.num_cameras() == 0) throw make_error("the calibration has no camera");
  const Eigen::Matrix3d R_imu_cam = calibration.T_imu_cam[0].rotation_matrix();
  const Eigen::Vector3d forward = R_imu_cam.col(2);  // optical axis
  Eigen::Vector3d up = -R_imu_cam.col(1);            // image up
  up = (up - up.dot(forward) * forward).normalized();
  Eigen::Matrix3d R_imu_head;
  R_imu_head.col(0) = forward;
  R_imu_head.col(2) = up;
  R_imu_head.col(1) = up.cross(forward);
  return SE3d(SO3d(Eigen::Matrix3d(R_imu_head)), Eigen::Vector3d::Zero()).inverse();
}

PoseSpline procedural_trajectory(const ProceduralOptions& options, const Scene& scene, const SE3d& T_head_imu) {
  if (!(options.duration_s > options.still_s + 1.0)) {
    throw make_error("trajectory duration {} s must exceed the still start {} s by at least 1 s", options.duration_s,
                     options.still_s);
  }
  // Knots every 10 ms: fine enough that the spline follows the motion's 2 Hz head bob closely.
  constexpr int64_t kDtNs = 10'000'000;
  const int64_t span_ns = static_cast<int64_t>(std::llround(options.duration_s * 1e9));
  std::vector<SE3d> control;
  // Two knots before the start and after the end, so the spline covers [t0, t0 + duration].
  for (int64_t t = -kDtNs; t <= span_ns + 2 * kDtNs; t += kDtNs) {
    const double tau =
        warped_time(static_cast<double>(t) * 1e-9, options.still_s, options.ramp_s) * options.speed_scale;
    control.push_back(head_pose(options.motion, tau, scene.path_center, scene.path_radius_m) * T_head_imu);
  }
  return PoseSpline(options.t0_ns - kDtNs, kDtNs, std::move(control));
}

}  // namespace vkvio::sim
