// SPDX-License-Identifier: BSD-3-Clause
// Where the rig goes: a recorded ground truth (EuRoC CSV, TUM) or a built-in procedural motion
// (figure eight, walk with head motion, car-like drive), every one as a C2 pose spline of the
// IMU (body) frame in the world (z up). Procedural motions start still and ease into motion.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/sim/pose_spline.hpp"
#include "vkvio/sim/scene.hpp"

namespace vkvio::sim {

enum class ProceduralMotion { FigureEight, Walk, Drive };

/// "figure8", "walk", "drive"; throws vkvio::Error naming the accepted names.
ProceduralMotion procedural_motion_from_name(std::string_view name);
std::string_view procedural_motion_name(ProceduralMotion motion);

/// The spline through a ground-truth file (EuRoC `t_ns,p,q[,…]` or TUM), resampled to uniform knots
/// at the file's median spacing: its control poses are the samples, so it passes within
/// millimetres of them, and the written ground truth is the spline itself.
PoseSpline spline_from_ground_truth(const std::filesystem::path& path);

/// T_head_imu for procedural motions: the rig is mounted so that camera 0 looks along the head's
/// forward axis (x forward, y left, z up) with its image upright.
SE3d head_mount(const camera::Calibration& calibration);

struct ProceduralOptions {
  ProceduralMotion motion = ProceduralMotion::FigureEight;
  double duration_s = 20.0;                   ///< whole span, the still start included
  double still_s = 2.0;                       ///< standing still first (for a static initialisation)
  double ramp_s = 1.5;                        ///< easing from still into full speed
  double speed_scale = 1.0;                   ///< multiplies the motion's pace
  int64_t t0_ns = 1'000'000'000'000'000'000;  ///< first timestamp (a plausible epoch in ns)
};

/// The motion, about the scene's path centre and radius, as the IMU frame's spline.
PoseSpline procedural_trajectory(const ProceduralOptions& options, const Scene& scene, const SE3d& T_head_imu);

}  // namespace vkvio::sim
