// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/simulation.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "vkvio/core/error.hpp"
#include "vkvio/core/version.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/output_folder.hpp"
#include "vkvio/io/png_io.hpp"
#include "vkvio/sim/imu_synthesis.hpp"
#include "vkvio/sim/random.hpp"
#include "vkvio/sim/sequence_files.hpp"
#include "vkvio/sim/simulation_checks.hpp"

namespace vkvio::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr float kBlindRadiance = 6.0f;  // a covered lens: dark, with the sensor's noise on top

camera::Calibration select_cameras(const camera::Calibration& all, const std::vector<int>& cameras,
                                   const fs::path& path) {
  if (all.num_cameras() == 0) throw make_error("{}: the calibration has no camera", path.string());
  if (cameras.empty()) return all;
  camera::Calibration out = all;
  out.T_imu_cam.clear();
  out.cameras.clear();
  out.resolution.clear();
  for (int c : cameras) {
    if (c < 0 || static_cast<std::size_t>(c) >= all.num_cameras()) {
      throw make_error("--cams: camera {} is not in {} (it has cameras 0..{})", c, path.string(),
                       all.num_cameras() - 1);
    }
    out.T_imu_cam.push_back(all.T_imu_cam[static_cast<std::size_t>(c)]);
    out.cameras.push_back(all.cameras[static_cast<std::size_t>(c)]);
    out.resolution.push_back(all.resolution[static_cast<std::size_t>(c)]);
  }
  return out;
}

/// What a simulation writes into its folder (and nothing else of the folder is touched).
const std::vector<std::string>& sequence_file_names() {
  static const std::vector<std::string> names{"mav0", "calib.json", "sequence.json"};
  return names;
}

/// Locks the output folder and returns it with a staging tree to render into: the sequence
/// (mav0/, calib.json, sequence.json) is moved into place only when complete, so an error, a full
/// disk or a kill never leaves a partial sequence, and --overwrite keeps the old one until then.
io::OutputFolder prepare_output(const SimulationOptions& options) {
  const fs::path& out = options.out_dir;
  if (out.empty()) throw make_error("no output folder given");
  io::OutputFolder folder(out, "vkvio simulate");
  for (const fs::path& stale : folder.remove_stale_temporaries(sequence_file_names())) {
    folder.add_warning(
        fmt::format("{}: removed a temporary left by a vkvio that was stopped while writing", stale.string()));
  }
  if ((fs::exists(out / "mav0") || fs::exists(out / "sequence.json")) && !options.overwrite) {
    throw make_error("{}: holds a sequence already (pass --overwrite to replace it)", out.string());
  }
  folder.check_writable();
  return folder;
}

/// Capture times of the frames inside [begin, end] at `rate`.
std::vector<int64_t> frame_times(int64_t begin_ns, int64_t end_ns, double rate_hz, int max_frames) {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) throw make_error("--cam-rate {} Hz is outside (0, 1000]", rate_hz);
  std::vector<int64_t> times;
  for (int64_t k = 0;; ++k) {
    const int64_t t = begin_ns + static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 / rate_hz));
    if (t > end_ns || (max_frames > 0 && static_cast<int>(times.size()) >= max_frames)) break;
    times.push_back(t);
  }
  return times;
}

}  // namespace

SimulationReport simulate(const SimulationOptions& options, const SimulationProgress& progress) {
  const auto t_run = Clock::now();
  check_simulation_values(options);
  SimulationReport report;
  const camera::Calibration calibration =
      select_cameras(io::load_calibration(options.calibration), options.cameras, options.calibration);
  if (calibration.num_cameras() > 6) {
    throw make_error("{}: {} cameras; the simulator renders 1 to 6 (pick some with --cams)",
                     options.calibration.string(), calibration.num_cameras());
  }
  const Scene scene = load_scene(options.scene);

  // The trajectory and the span of the frames.
  const int64_t pad_ns = static_cast<int64_t>(std::llround(options.imu_pad_s * 1e9));
  std::optional<PoseSpline> spline;
  int64_t begin_ns = 0, end_ns = 0;
  if (!options.ground_truth.empty()) {
    spline.emplace(spline_from_ground_truth(options.ground_truth));
    const int64_t t0 = spline->first_knot_ns();  // the file's first sample
    begin_ns = std::max(spline->begin_ns() + pad_ns, t0 + static_cast<int64_t>(std::llround(options.t_start_s * 1e9)));
    end_ns = spline->end_ns() - pad_ns;
    if (options.t_end_s >= 0.0)
      end_ns = std::min(end_ns, t0 + static_cast<int64_t>(std::llround(options.t_end_s * 1e9)));
  } else {
    spline.emplace(procedural_trajectory(options.procedural, scene, head_mount(calibration)));
    const int64_t t0 = options.procedural.t0_ns;
    begin_ns = std::max(t0 + pad_ns, t0 + static_cast<int64_t>(std::llround(options.t_start_s * 1e9)));
    end_ns = t0 + static_cast<int64_t>(std::llround(options.procedural.duration_s * 1e9)) - pad_ns;
    if (options.t_end_s >= 0.0)
      end_ns = std::min(end_ns, t0 + static_cast<int64_t>(std::llround(options.t_end_s * 1e9)));
  }

  // The IMU: synthesised, or the real file's samples in the span.
  SynthesisedImu imu;
  const bool real_imu = !options.imu_file.empty();
  if (real_imu) {
    imu.samples = read_imu_csv(options.imu_file);
    if (imu.samples.empty()) throw make_error("{}: has no IMU samples", options.imu_file.string());
    begin_ns = std::max(begin_ns, imu.samples.front().t_ns + pad_ns);
    end_ns = std::min(end_ns, imu.samples.back().t_ns - pad_ns);
  }
  std::vector<int64_t> capture_ns = frame_times(begin_ns, end_ns, options.camera_rate_hz, options.max_frames);
  if (capture_ns.empty()) {
    throw make_error("the trajectory leaves no frame in the window (check --t-start / --t-end / --duration)");
  }
  const int64_t imu_begin = capture_ns.front() - pad_ns, imu_end = capture_ns.back() + pad_ns;
  if (real_imu) {
    std::vector<ImuSample> kept;
    for (const ImuSample& s : imu.samples) {
      if (s.t_ns >= imu_begin && s.t_ns <= imu_end) kept.push_back(s);
    }
    imu.samples = std::move(kept);
  } else {
    ImuSynthesisOptions imu_options;
    imu_options.rate_hz = options.imu_rate_hz > 0.0 ? options.imu_rate_hz : calibration.imu.imu_update_rate_hz;
    imu_options.noise = options.imu_noise;
    imu_options.seed = options.seed;
    camera::ImuCalibration sensor = calibration.imu;
    if (options.gyro_noise_density >= 0.0) sensor.gyro_noise_std.setConstant(options.gyro_noise_density);
    if (options.accel_noise_density >= 0.0) sensor.accel_noise_std.setConstant(options.accel_noise_density);
    if (options.gyro_bias_walk >= 0.0) sensor.gyro_bias_std.setConstant(options.gyro_bias_walk);
    if (options.accel_bias_walk >= 0.0) sensor.accel_bias_std.setConstant(options.accel_bias_walk);
    imu = synthesise_imu(*spline, sensor, imu_begin, imu_end, imu_options);
  }

  // The scene must hold every camera centre at every frame.
  report.min_clearance_m = std::numeric_limits<double>::infinity();
  for (int64_t t : capture_ns) {
    const SE3d T_world_imu = spline->evaluate(t).T_world_body;
    for (std::size_t c = 0; c < calibration.num_cameras(); ++c) {
      const Eigen::Vector3d centre = (T_world_imu * calibration.T_imu_cam[c]).translation();
      const double t_s = static_cast<double>(t - capture_ns.front()) * 1e-9;
      const double margin = scene.room_margin_m(centre);
      if (margin < options.room_margin_m) {
        throw make_error(
            "{}: camera {} is {:.2f} m from the room's walls at {:.2f} s (at [{:.2f}, {:.2f}, {:.2f}]); "
            "the scene needs at least --room-margin {} m",
            options.scene.string(), c, margin, t_s, centre.x(), centre.y(), centre.z(), options.room_margin_m);
      }
      std::string nearest;
      const double clearance = scene.clearance_m(centre, &nearest);
      if (clearance < options.clearance_m) {
        throw make_error(
            "{}: camera {} passes {:.2f} m from '{}' at {:.2f} s; the scene needs at least --clearance {} m",
            options.scene.string(), c, clearance, nearest, t_s, options.clearance_m);
      }
      if (clearance < report.min_clearance_m) {
        report.min_clearance_m = clearance;
        report.nearest_object = nearest;
      }
    }
  }

  // Written camera timestamps: capture + offset + jitter, kept strictly increasing.
  const Faults& faults = options.faults;
  std::vector<int64_t> stamp_ns(capture_ns.size());
  const int64_t offset_ns = static_cast<int64_t>(std::llround(faults.time_offset_ms * 1e6));
  for (std::size_t i = 0; i < capture_ns.size(); ++i) {
    int64_t jitter = 0;
    if (faults.timestamp_jitter_ms > 0.0) {
      RandomStream rng(options.seed, hash_combine(0x717E, i));
      jitter = static_cast<int64_t>(std::llround(rng.normal() * faults.timestamp_jitter_ms * 1e6));
    }
    stamp_ns[i] = capture_ns[i] + offset_ns + jitter;
    if (i > 0 && stamp_ns[i] <= stamp_ns[i - 1]) stamp_ns[i] = stamp_ns[i - 1] + 1'000'000;
  }
  const double last_imu_s =
      imu.samples.empty() ? 0.0 : static_cast<double>(imu.samples.back().t_ns - capture_ns.front()) * 1e-9;
  check_faults_apply(faults, {calibration.num_cameras(), capture_ns.size(),
                              static_cast<double>(capture_ns.back() - capture_ns.front()) * 1e-9, last_imu_s});

  io::OutputFolder folder = prepare_output(options);
  report.warnings = folder.warnings();
  SimulationOptions staged = options;  // the same options, written into the staging tree
  staged.out_dir = folder.stage_tree();
  std::vector<std::unique_ptr<CameraRays>> rays;
  for (std::size_t c = 0; c < calibration.num_cameras(); ++c) {
    rays.push_back(std::make_unique<CameraRays>(calibration.cameras[c], calibration.resolution[c].x(),
                                                calibration.resolution[c].y(), options.quality));
  }

  std::vector<std::size_t> written_frames;
  double render_s = 0.0;
  std::size_t rendered = 0;
  tbb::task_group writers;
  for (std::size_t i = 0; i < capture_ns.size(); ++i) {
    const int frame = static_cast<int>(i);
    if (progress) progress(i, capture_ns.size());
    if (options.stop != nullptr && options.stop->load()) {
      // Stopped by a signal: the frames so far make a complete, shorter sequence.
      report.interrupted = true;
      capture_ns.resize(i);
      stamp_ns.resize(i);
      break;
    }
    if (faults.dropped_frames.contains(frame)) continue;
    written_frames.push_back(i);
    const double t_s = static_cast<double>(capture_ns[i] - capture_ns.front()) * 1e-9;
    auto images = std::make_shared<std::vector<Image8>>(calibration.num_cameras());
    const auto t_frame = Clock::now();
    tbb::parallel_for(std::size_t{0}, calibration.num_cameras(), [&](std::size_t c) {
      const int cam = static_cast<int>(c);
      const CameraRays& r = *rays[c];
      const uint64_t noise_key = hash_combine(hash_combine(options.seed, static_cast<uint64_t>(capture_ns[i])), c);
      if (faults.black_image(cam, frame) || faults.saturated_image(cam, frame)) {
        (*images)[c] = Image8(r.width(), r.height(), faults.black_image(cam, frame) ? 0 : 255);
        return;
      }
      std::vector<float> radiance;
      if (faults.blind_at(cam, t_s)) {
        radiance.assign(static_cast<std::size_t>(r.width()) * r.height(), kBlindRadiance);
      } else if (faults.motion_blur_ms > 0.0) {
        // The exposure window centred on the capture time, integrated with n renders.
        const int n = std::max(2, faults.motion_blur_samples);
        const double window_ns = faults.motion_blur_ms * 1e6;
        radiance.assign(static_cast<std::size_t>(r.width()) * r.height(), 0.0f);
        for (int s = 0; s < n; ++s) {
          const int64_t t = capture_ns[i] + static_cast<int64_t>(std::llround(window_ns * ((s + 0.5) / n - 0.5)));
          const int64_t t_clamped = std::clamp(t, spline->begin_ns(), spline->end_ns());
          const std::vector<float> sub =
              r.render(scene, spline->evaluate(t_clamped).T_world_body * calibration.T_imu_cam[c]);
          for (std::size_t p = 0; p < sub.size(); ++p) radiance[p] += sub[p] / static_cast<float>(n);
        }
      } else {
        radiance = r.render(scene, spline->evaluate(capture_ns[i]).T_world_body * calibration.T_imu_cam[c]);
      }
      (*images)[c] = expose(radiance, r.valid_mask(), r.width(), r.height(), static_cast<float>(faults.gain(frame)),
                            static_cast<float>(options.pixel_noise), noise_key);
    });
    render_s += std::chrono::duration<double>(Clock::now() - t_frame).count();
    ++rendered;
    // PNGs are written while the next frame renders.
    writers.run([&staged, &faults, images, frame, stamp = stamp_ns[i]] {
      for (std::size_t c = 0; c < images->size(); ++c) {
        if (faults.image_dropped(static_cast<int>(c), frame)) continue;
        io::write_png(camera_image_path(staged.out_dir, c, stamp), (*images)[c], io::PngEncoding::fast);
      }
    });
    if (rendered % 8 == 0) writers.wait();  // bounds the images held in memory
  }
  writers.wait();
  if (capture_ns.empty()) throw make_error("stopped before the first frame: nothing written");
  if (progress && !report.interrupted) progress(capture_ns.size(), capture_ns.size());

  // The IMU with its gaps, the ground truth, the frame lists, the calibration, how it was made.
  std::vector<ImuSample> imu_written;
  for (const ImuSample& s : imu.samples) {
    if (!faults.in_imu_gap(static_cast<double>(s.t_ns - capture_ns.front()) * 1e-9)) imu_written.push_back(s);
  }
  write_imu_csv(staged.out_dir, imu_written);
  write_ground_truth_csv(staged.out_dir, *spline, imu, real_imu, imu_begin, imu_end);
  std::vector<int64_t> stamps;
  for (std::size_t i : written_frames) stamps.push_back(stamp_ns[i]);
  for (std::size_t c = 0; c < calibration.num_cameras(); ++c) write_camera_csv(staged.out_dir, c, stamps);
  io::save_calibration_json(calibration, staged.out_dir / "calib.json");

  report.frames = written_frames.size();
  report.imu_samples = imu_written.size();
  report.render_ms_per_frame = rendered > 0 ? 1e3 * render_s / static_cast<double>(rendered) : 0.0;
  std::vector<double> valid;
  for (const auto& r : rays) valid.push_back(r->valid_fraction());
  write_sequence_json(SequenceDescription{staged, calibration, scene, capture_ns, stamps, report, real_imu, valid});
  folder.commit({"sequence.json"});  // sequence.json last: it says the rest is complete
  report.total_s = std::chrono::duration<double>(Clock::now() - t_run).count();
  return report;
}

}  // namespace vkvio::sim
