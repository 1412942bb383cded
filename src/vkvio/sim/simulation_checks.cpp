// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/simulation_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string_view>
#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::sim {
namespace {

/// `value` must lie in [low, high] (an open end where `open_low` / `open_high`).
void require_range(double value, std::string_view option, double low, double high, bool open_low, bool open_high,
                   std::string_view unit) {
  const bool inside =
      std::isfinite(value) && (open_low ? value > low : value >= low) && (open_high ? value < high : value <= high);
  if (inside) return;
  throw make_error("{} {}: expected {} in {}{}, {}{}", option, value, unit, open_low ? "(" : "[", low, high,
                   open_high ? ")" : "]");
}

/// -1 (the calibration's value) or a finite value >= 0.
void require_calibration_or_non_negative(double value, std::string_view option, std::string_view unit) {
  if (value == -1.0 || (std::isfinite(value) && value >= 0.0)) return;
  throw make_error("{} {}: expected -1 (the calibration's) or a {} >= 0", option, value, unit);
}

void require_camera(int camera, std::string_view option, std::size_t num_cameras) {
  if (camera >= 0 && static_cast<std::size_t>(camera) < num_cameras) return;
  throw make_error("{}: camera {} is not in the rig (it has cameras 0..{}; --cams renumbers them from 0)", option,
                   camera, num_cameras - 1);
}

void require_frames(const FrameSelection& frames, std::string_view option, std::size_t num_frames) {
  if (frames.empty() || static_cast<std::size_t>(frames.first_frame()) < num_frames) return;
  throw make_error("{} '{}': frame {} is beyond the window's {} frames (0..{}): the fault would never apply", option,
                   frames.to_string(), frames.first_frame(), num_frames, num_frames - 1);
}

}  // namespace

void check_simulation_values(const SimulationOptions& o) {
  constexpr double kInf = INFINITY;
  if (o.ground_truth.empty()) {
    require_range(o.procedural.duration_s, "--duration", 0.0, 3600.0, true, false, "seconds");
    require_range(o.procedural.still_s, "--still", 0.0, o.procedural.duration_s, false, true,
                  "seconds (under --duration)");
    require_range(o.procedural.speed_scale, "--speed", 0.0, 100.0, true, false, "a pace factor");
  }
  require_range(o.t_start_s, "--t-start", 0.0, kInf, false, true, "seconds");
  if (o.t_end_s != -1.0)
    require_range(o.t_end_s, "--t-end", o.t_start_s, kInf, true, true, "-1 (to the end) or seconds after --t-start");
  require_range(o.camera_rate_hz, "--cam-rate", 0.0, 1000.0, true, false, "Hz");
  if (o.max_frames < 0) throw make_error("--max-frames {}: expected a frame count >= 0 (0: all)", o.max_frames);
  if (o.imu_rate_hz != 0.0)
    require_range(o.imu_rate_hz, "--imu-rate", 0.0, 100000.0, true, false, "0 (the calibration's) or Hz");
  require_calibration_or_non_negative(o.gyro_noise_density, "--gyro-noise", "density [rad/s/sqrt(Hz)]");
  require_calibration_or_non_negative(o.accel_noise_density, "--accel-noise", "density [m/s^2/sqrt(Hz)]");
  require_calibration_or_non_negative(o.gyro_bias_walk, "--gyro-walk", "random walk [rad/s^2/sqrt(Hz)]");
  require_calibration_or_non_negative(o.accel_bias_walk, "--accel-walk", "random walk [m/s^3/sqrt(Hz)]");
  require_range(o.imu_pad_s, "--imu-pad", 0.0, 60.0, false, false, "seconds");
  require_range(o.quality.supersample, "--ss", 1, 16, false, false, "rays per pixel side");
  require_range(o.quality.edge_samples, "--edge-ss", 1, 16, false, false, "rays per pixel side");
  require_range(o.pixel_noise, "--noise", 0.0, 255.0, false, false, "grey levels");
  require_range(o.clearance_m, "--clearance", 0.0, kInf, false, true, "metres");
  require_range(o.room_margin_m, "--room-margin", 0.0, kInf, false, true, "metres");
  const Faults& f = o.faults;
  require_range(f.motion_blur_ms, "--motion-blur", 0.0, 1000.0, false, false, "milliseconds");
  if (f.motion_blur_ms > 0.0) require_range(f.motion_blur_samples, "--blur-samples", 2, 256, false, false, "renders");
  require_range(f.timestamp_jitter_ms, "--jitter", 0.0, 1000.0, false, false, "milliseconds");
  require_range(f.time_offset_ms, "--time-offset", -1e6, 1e6, false, false, "milliseconds");
  for (const ExposureChange& e : f.exposure)
    require_range(e.gain, "--exposure gain", 0.0, 1000.0, false, false, "a factor");
}

void check_faults_apply(const Faults& f, const SimulationWindow& w) {
  for (const auto& [list, option] : {std::pair{&f.dropped_images, "--drop-image"}, std::pair{&f.black, "--black"},
                                     std::pair{&f.saturated, "--saturate"}}) {
    for (const CameraFrames& c : *list) {
      require_camera(c.camera, option, w.num_cameras);
      require_frames(c.frames, option, w.num_frames);
    }
  }
  require_frames(f.dropped_frames, "--drop-frames", w.num_frames);
  for (const ExposureChange& e : f.exposure) require_frames(e.frames, "--exposure", w.num_frames);
  for (const BlindCamera& b : f.blind) {
    require_camera(b.camera, "--blind", w.num_cameras);
    if (b.from_s > w.last_frame_s) {
      throw make_error(
          "--blind {}:{}: {} s is after the window's last frame ({:.3f} s after the first): the fault "
          "would never apply",
          b.camera, b.from_s, b.from_s, w.last_frame_s);
    }
  }
  for (const TimeSpan& g : f.imu_gaps) {
    if (g.start_s > w.last_imu_s) {
      throw make_error(
          "--imu-gap {}:{}: {} s is after the IMU's last sample ({:.3f} s after the first frame): the "
          "fault would never apply",
          g.start_s, g.duration_s, g.start_s, w.last_imu_s);
    }
  }
}

}  // namespace vkvio::sim
