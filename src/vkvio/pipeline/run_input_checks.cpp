// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/run_input_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "vkvio/camera/calibration_checks.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::pipeline {
namespace {

constexpr double kSameCentreM = 1e-3;  // camera/calibration_checks.cpp reports those

void check_backend_against(const backend::BackendConfig& config, const io::DatasetReader& dataset,
                           const camera::Calibration& calibration, const RunInputOptions& options, InputFindings& out) {
  const std::string file = options.config.empty() ? std::string("backend config (defaults)") : options.config;
  for (std::size_t cam = 1; cam < calibration.num_cameras() && cam < calibration.T_imu_cam.size(); ++cam) {
    if (!camera::views_overlap(calibration, 0, cam)) continue;
    const double baseline = camera::baseline_m(calibration, 0, cam);
    if (baseline >= kSameCentreM && baseline < config.min_triangulation_dist_m) {
      out.warning(
          fmt::format("{}: value0.config.vio_min_triangulation_dist = {} m exceeds the {:.4f} m baseline of "
                      "cameras 0 and {} ({}): stereo never triangulates, landmarks come from motion only",
                      file, config.min_triangulation_dist_m, baseline, cam, options.calibration));
    }
  }
  if (config.max_iterations == 0) {
    out.forcible_error(
        fmt::format("{}: value0.config.vio_max_iterations = 0: the backend never optimises, poses are "
                    "IMU predictions only",
                    file));
  }
  const std::vector<ImuSample>& imu = dataset.imu();
  if (imu.size() >= 2) {
    std::vector<int64_t> t(imu.size());
    for (std::size_t k = 0; k < imu.size(); ++k) t[k] = imu[k].t_ns;
    const int64_t step = io::median_step_ns(t);
    if (step > 0 && config.imu_gap_ns <= step) {
      out.warning(
          fmt::format("{}: value0.config.vio_imu_gap_ms = {:.3f} ms is not above the IMU's sample interval "
                      "{:.3f} ms ({}): every IMU step counts as a gap and gets the loose gap noise",
                      file, static_cast<double>(config.imu_gap_ns) * 1e-6, static_cast<double>(step) * 1e-6,
                      dataset.info().imu_path.string()));
    }
  }
}

}  // namespace

RunInputOptions run_input_options(std::string calibration, std::string config, bool force, bool needs_imu) {
  RunInputOptions options;
  options.calibration = std::move(calibration);
  options.config = std::move(config);
  options.force = force;
  options.needs_imu = needs_imu;
  return options;
}

void RunInputs::restrict(io::FrameStreamOptions& options) const {
  const std::size_t first = std::max(options.first_frame, covered.first);
  const std::size_t available = covered.end > first ? covered.end - first : 0;
  options.first_frame = first;
  options.max_frames = std::min(options.max_frames, available);
}

RunInputs check_run_inputs(const io::DatasetReader& dataset, const camera::Calibration& calibration,
                           const frontend::FrontendConfig& frontend_config,
                           const backend::BackendConfig* backend_config, const RunInputOptions& options) {
  RunInputs result;
  InputFindings& out = result.findings;
  result.covered = {0, dataset.info().num_frames};
  // The most fundamental missing input first: a dataset without the IMU a run needs is named
  // before any IMU field of the calibration, which then does not matter.
  const bool imu_missing = options.needs_imu && dataset.imu().empty();
  if (imu_missing) result.covered = io::check_imu_coverage(dataset, out);
  io::check_against_calibration(dataset, calibration, options.calibration, out);
  camera::check_calibration(calibration, options.calibration, out, /*imu_fields=*/options.needs_imu && !imu_missing);
  frontend::check_frontend_config(frontend_config, calibration, options.config, out);
  io::check_sensor_rates(dataset, calibration, options.calibration, out, options.needs_imu && !imu_missing);
  if (options.needs_imu && !imu_missing) {
    result.covered = io::check_imu_coverage(dataset, out);
    io::check_imu_units(dataset, out);
  }
  if (backend_config != nullptr) check_backend_against(*backend_config, dataset, calibration, options, out);
  return result;
}

RunInputs require_run_inputs(const io::DatasetReader& dataset, const camera::Calibration& calibration,
                             const frontend::FrontendConfig& frontend_config,
                             const backend::BackendConfig* backend_config, const RunInputOptions& options) {
  RunInputs result = check_run_inputs(dataset, calibration, frontend_config, backend_config, options);
  for (const std::string& warning : result.findings.warnings(options.force)) emit_warning(options.on_warning, warning);
  std::vector<std::string> errors;
  for (const InputFinding& f : result.findings.items()) {
    if (f.level != InputFinding::Level::Error || (options.force && f.forcible)) continue;
    errors.push_back(f.forcible ? f.message + " [--force accepts it]" : f.message);
  }
  if (!errors.empty()) {
    std::string message = errors.front();
    // One error per line: main prints "error: " before the first, these carry their own.
    for (std::size_t i = 1; i < errors.size(); ++i) message += "\nerror: " + errors[i];
    throw Error(message);
  }
  return result;
}

const char* force_help() {
  return "run although the input checks found a problem a user can have a reason for (principal point outside the "
         "image, two cameras at one optical centre, a camera > 10 m from the IMU, an IMU bias > 5 m/s² or 1 rad/s, an "
         "IMU slower than 20 Hz, an accelerometer far from gravity or a gyro in deg/s, a pyramid top level < 16 px, a "
         "mask covering a whole image, a safe radius under half a "
         "cell, vio_max_iterations 0); these then print as warnings";
}

}  // namespace vkvio::pipeline
