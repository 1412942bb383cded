// SPDX-License-Identifier: BSD-3-Clause
// Backend benchmark on the real pipeline's input, without images.
//   --record DATASET --calib C [--config J] --out rec.bin
//       runs the CPU frontend and the backend synchronously over the dataset (as `vkvio run
//       --sync`) and records what the backend got: IMU samples, frontend results, resets, plus
//       the ground truth.
//   --replay rec.bin --calib C [--config J] --threads 1,2 [--repeats R] [--json out.json]
//       plays the recording into fresh estimators and times every add_frame (mean, median, p99,
//       max, per phase), with ATE/RTE and a hash of the trajectory (equal hashes: bit-identical).
// Reports only; never asserts.
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "backend_replay_report.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/backend/input_recording.hpp"
#include "vkvio/backend/sqrt_vio_estimator.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/trajectory_io.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace {

using namespace vkvio;
using bench::FrameKind;
using bench::phase_names;
using bench::phases_of;
using bench::print_serial_shares;
using bench::print_slowest_frames;
using bench::RunResult;
using bench::Stat;
using bench::write_frames_csv;

struct Options {
  std::string record_dataset;
  std::string replay_file;
  std::string calib;
  std::string config;
  std::string out;
  std::string json;
  std::string trajectory;
  std::string states;
  std::string frames;
  std::vector<int> threads{1};
  int repeats = 3;
  int warmup_frames = 20;
  int frontend_threads = 0;
  std::size_t max_frames = SIZE_MAX;
  bool use_double = false;
};

backend::BackendConfig backend_config(const Options& o) {
  backend::BackendConfig c;
  if (!o.config.empty()) c = backend::load_backend_config(o.config);
  if (o.use_double) c.use_double = true;
  c.validate();
  return c;
}

io::Trajectory to_trajectory(const std::vector<io::StampedPose>& poses) {
  io::Trajectory t;
  t.poses = poses;
  return t;
}

io::Trajectory ground_truth_of(const backend::BackendRecording& rec) {
  io::Trajectory t;
  for (const auto& g : rec.ground_truth) t.poses.push_back({g.t_ns, g.T_world_imu});
  return t;
}

/// FNV-1a over the bytes of every pose: equal for bit-identical trajectories.
uint64_t trajectory_hash(const std::vector<io::StampedPose>& poses) {
  uint64_t h = 1469598103934665603ull;
  const auto mix = [&](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  for (const io::StampedPose& p : poses) {
    mix(&p.t_ns, sizeof(p.t_ns));
    mix(p.T_world_body.translation().data(), 3 * sizeof(double));
    mix(p.T_world_body.unit_quaternion().coeffs().data(), 4 * sizeof(double));
  }
  return h;
}

void record(const Options& o) {
  const camera::Calibration calib = io::load_calibration(o.calib);
  frontend::FrontendConfig fe_config;
  if (!o.config.empty()) fe_config = frontend::load_frontend_config(o.config);
  fe_config.num_threads = o.frontend_threads;
  fe_config.validate();
  const backend::BackendConfig be_config = backend_config(o);
  const auto dataset = io::open_dataset(o.record_dataset);
  if (dataset->imu().empty()) throw make_error("{}: the dataset has no IMU", o.record_dataset);

  backend::BackendRecording rec;
  rec.num_cameras = static_cast<int>(calib.num_cameras());
  for (const io::GroundTruthPose& g : dataset->ground_truth()) rec.ground_truth.push_back({g.t_ns, g.T_world_imu});

  odometry::OdometryConfig od_config = odometry::OdometryConfig::from(fe_config, be_config);
  od_config.synchronous = true;  // the frontend sees the predictions of exactly this backend: reproducible
  od_config.imu_source = dataset->info().imu_path.string();
  // The frontend of make_odometry(), with an estimator that records what it is given.
  odometry::Odometry odo(od_config, frontend::make_frontend("cpu", fe_config, calib), [&] {
    return std::make_unique<backend::RecordingEstimator>(backend::make_vio_estimator(be_config, calib), rec);
  });

  io::FrameStreamOptions stream_options;
  stream_options.max_frames = o.max_frames;
  io::FrameStream stream(*dataset, stream_options);
  const std::vector<ImuSample>& imu = dataset->imu();
  std::size_t next_imu = 0;
  std::vector<io::StampedPose> poses;
  const auto collect = [&] {
    for (const auto& r : odo.take_results()) {
      if (r.pose) poses.push_back({r.t_ns, r.pose->T_world_imu});
    }
  };
  std::size_t frames = 0;
  while (auto fs = stream.next()) {
    // As `vkvio run` feeds it: the IMU up to and including the first sample at or after the frame.
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < fs->t_ns)) odo.push_imu(imu[next_imu++]);
    odo.push_frame_set(std::move(*fs));
    collect();
    if (++frames % 100 == 0) fmt::print(stderr, "\rrecorded {} frames", frames);
  }
  while (next_imu < imu.size()) odo.push_imu(imu[next_imu++]);
  odo.finish();
  collect();
  fmt::print(stderr, "\n");
  backend::write_recording(o.out, rec);
  fmt::print("recorded {} frames, {} events, {} poses into {} ({:.1f} MB)\n", rec.num_frames(), rec.events.size(),
             poses.size(), o.out, static_cast<double>(std::filesystem::file_size(o.out)) * 1e-6);
  if (!rec.ground_truth.empty() && poses.size() >= 2) {
    const eval::TrajectoryEvaluation ev = eval::evaluate_trajectory(to_trajectory(poses), ground_truth_of(rec));
    fmt::print("  pipeline run: ATE {:.4f} m  RTE {:.4f} m  trajectory hash {:016x}\n", ev.ate.rmse, ev.rte.rmse,
               trajectory_hash(poses));
  }
}

/// CPU time of the whole process (all threads), ms: on a loaded shared machine it moves much less
/// than wall time, so it is the figure to compare builds by there.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

/// Every frame's full estimate, for the drift analysis (tools/drift_analysis.py): EuRoC ground-truth
/// column order, t_ns, p xyz, q wxyz, v xyz, gyro bias xyz, accel bias xyz (the estimator's biases,
/// which are on top of the calibration's static ones). Staged and renamed: never half-written.
void write_states(const std::string& path, const std::vector<backend::PoseEstimate>& states) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw make_error("--states {}: cannot open for writing", path);
    out << "#t_ns,px,py,pz,qw,qx,qy,qz,vx,vy,vz,bgx,bgy,bgz,bax,bay,baz\n";
    for (const backend::PoseEstimate& e : states) {
      const Eigen::Vector3d p = e.T_world_imu.translation();
      const Eigen::Quaterniond q = e.T_world_imu.unit_quaternion();
      out << fmt::format(
          "{},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
          "{:.9g}\n",
          e.t_ns, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), e.v_world_imu.x(), e.v_world_imu.y(),
          e.v_world_imu.z(), e.bias_gyro.x(), e.bias_gyro.y(), e.bias_gyro.z(), e.bias_accel.x(), e.bias_accel.y(),
          e.bias_accel.z());
    }
    if (!out.flush()) throw make_error("--states {}: write failed", path);
  }
  std::filesystem::rename(tmp, path);
}

const backend::FramePhaseTimes* phase_times(const backend::VioEstimator& e) {
  if (const auto* f = dynamic_cast<const backend::SqrtVioEstimator<float>*>(&e)) return &f->last_phase_times();
  if (const auto* d = dynamic_cast<const backend::SqrtVioEstimator<double>*>(&e)) return &d->last_phase_times();
  return nullptr;
}

RunResult replay_once(const backend::BackendRecording& rec, const backend::BackendConfig& config,
                      const camera::Calibration& calib, int warmup_frames) {
  RunResult out;
  std::unique_ptr<backend::VioEstimator> est = backend::make_vio_estimator(config, calib);
  int frame = 0;
  for (const backend::RecordedEvent& e : rec.events) {
    if (e.kind == backend::RecordedEvent::Kind::Reset) {
      est = backend::make_vio_estimator(config, calib);
    } else if (e.kind == backend::RecordedEvent::Kind::Imu) {
      est->add_imu(e.imu);
    } else {
      const double cpu_start = process_cpu_ms();
      Stopwatch watch;
      std::optional<backend::PoseEstimate> pose;
      try {
        pose = est->add_frame(e.frame);
      } catch (const Error&) {
        ++out.failures;  // the pipeline replaced the estimator here: a Reset event follows
        continue;
      }
      const double ms = watch.elapsed_ms();
      const double cpu = process_cpu_ms() - cpu_start;
      if (!pose) continue;
      out.poses.push_back({pose->t_ns, pose->T_world_imu});
      out.states.push_back(*pose);
      if (frame++ < warmup_frames) continue;
      out.add_frame_ms.push_back(ms);
      out.cpu_ms.push_back(cpu);
      out.iterations += pose->num_iterations;
      out.landmarks += pose->num_landmarks;
      out.observations += pose->num_observations;
      FrameKind kind;
      kind.keyframe = pose->is_keyframe;
      kind.iterations = pose->num_iterations;
      kind.landmarks = pose->num_landmarks;
      kind.observations = pose->num_observations;
      if (const backend::FramePhaseTimes* t = phase_times(*est)) {
        const auto phases = phases_of(*t);
        std::vector<double> values;
        double timed = 0;
        for (const auto& [name, v] : phases) {
          values.push_back(v);
          timed += v;
        }
        values.push_back(std::max(0.0, ms - timed));
        out.phase_sum_ms.resize(values.size(), 0.0);
        for (std::size_t i = 0; i < values.size(); ++i) out.phase_sum_ms[i] += values[i];
        out.phase_ms.push_back(std::move(values));
        kind.marginalized_keyframe = t->marginalized_keyframe;
        kind.marginalized_landmarks = t->marginalized_landmarks;
      }
      out.kinds.push_back(kind);
    }
  }
  return out;
}

void replay(const Options& o) {
  const camera::Calibration calib = io::load_calibration(o.calib);
  const backend::BackendConfig config = backend_config(o);
  const backend::BackendRecording rec = backend::read_recording(o.replay_file);
  if (rec.num_cameras != static_cast<int>(calib.num_cameras())) {
    throw make_error("{}: recorded with {} cameras, the calibration {} has {}", o.replay_file, rec.num_cameras, o.calib,
                     calib.num_cameras());
  }
  nlohmann::json json;
  json["recording"] = o.replay_file;
  json["frames"] = rec.num_frames();
  json["hardware_threads"] = std::thread::hardware_concurrency();
  json["warmup_frames"] = o.warmup_frames;
  json["estimator"] = config.use_double ? "double" : "float";
  fmt::print("backend_replay  {}  {} frames  estimator={}  hardware_threads={}  warm-up {} frames\n", o.replay_file,
             rec.num_frames(), config.use_double ? "double" : "float", std::thread::hardware_concurrency(),
             o.warmup_frames);
  std::vector<std::pair<int, std::vector<double>>> phase_means;  // per thread count, per phase
  std::vector<double> phase_means_total;
  for (const int threads : o.threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    std::vector<double> means, medians, p99s, maxes, cpu_means;
    std::vector<RunResult> runs;
    for (int r = 0; r < o.repeats; ++r) {
      runs.push_back(replay_once(rec, config, calib, o.warmup_frames));
      const Stat s = Stat::of(runs.back().add_frame_ms);
      means.push_back(s.mean);
      medians.push_back(s.median);
      p99s.push_back(s.p99);
      maxes.push_back(s.max);
      cpu_means.push_back(Stat::of(runs.back().cpu_ms).mean);
    }
    // The run with the median mean stands for this thread count (other users of the machine
    // inflate some runs); every run's mean is listed beside it.
    std::vector<std::size_t> order(runs.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return means[a] < means[b]; });
    const RunResult& rep = runs[order[order.size() / 2]];
    const Stat s = Stat::of(rep.add_frame_ms);
    const auto n = static_cast<double>(std::max<std::size_t>(1, rep.add_frame_ms.size()));
    const uint64_t hash = trajectory_hash(rep.poses);
    bool all_same = true;
    for (const RunResult& run : runs) all_same = all_same && trajectory_hash(run.poses) == hash;
    nlohmann::json j;
    j["threads"] = threads;
    j["add_frame_ms"] = {{"mean", s.mean}, {"median", s.median}, {"p99", s.p99}, {"max", s.max}};
    j["run_means_ms"] = means;
    j["cpu_ms_mean"] = Stat::of(rep.cpu_ms).mean;
    j["run_cpu_means_ms"] = cpu_means;
    j["iterations_per_frame"] = rep.iterations / n;
    j["landmarks_mean"] = rep.landmarks / n;
    j["observations_mean"] = rep.observations / n;
    j["failures"] = rep.failures;
    j["trajectory_hash"] = fmt::format("{:016x}", hash);
    j["runs_bit_identical"] = all_same;
    fmt::print("threads {:2}  add_frame mean {:.3f} ms  median {:.3f}  p99 {:.3f}  max {:.2f}   (run means:", threads,
               s.mean, s.median, s.p99, s.max);
    for (const double m : means) fmt::print(" {:.3f}", m);
    fmt::print(")\n  process CPU per frame {:.3f} ms (run CPU means:", Stat::of(rep.cpu_ms).mean);
    for (const double m : cpu_means) fmt::print(" {:.3f}", m);
    fmt::print(")\n  window {:.0f} landmarks {:.0f} observations, {:.2f} iterations/frame, {} failures\n",
               rep.landmarks / n, rep.observations / n, rep.iterations / n, rep.failures);
    if (!rep.phase_sum_ms.empty()) {
      const std::vector<std::string> names = phase_names();
      fmt::print("  phases (ms per frame):");
      nlohmann::json pj;
      std::vector<double> phase_mean;
      for (std::size_t i = 0; i < names.size(); ++i) {
        phase_mean.push_back(rep.phase_sum_ms[i] / n);
        fmt::print(" {} {:.3f}", names[i], phase_mean.back());
        pj[names[i]] = phase_mean.back();
      }
      fmt::print("\n");
      j["phases_ms"] = pj;
      phase_means.emplace_back(threads, phase_mean);
      phase_means_total.push_back(s.mean);
      j["slowest_frames"] = print_slowest_frames(rep, names, s.p99);
    }
    if (!rec.ground_truth.empty() && rep.poses.size() >= 2) {
      const eval::TrajectoryEvaluation ev = eval::evaluate_trajectory(to_trajectory(rep.poses), ground_truth_of(rec));
      fmt::print("  ATE {:.5f} m  RTE {:.5f} m  ", ev.ate.rmse, ev.rte.rmse);
      j["ate_rmse_m"] = ev.ate.rmse;
      j["rte_rmse_m"] = ev.rte.rmse;
    }
    fmt::print("trajectory hash {:016x} ({} poses){}\n", hash, rep.poses.size(),
               all_same ? ", every repeat identical" : ", REPEATS DIFFER");
    json["runs"].push_back(j);
    if (!o.trajectory.empty()) {
      io::write_trajectory(fmt::format("{}.threads{}.txt", o.trajectory, threads), rep.poses,
                           io::TrajectoryFormat::Tum);
    }
    if (!o.states.empty()) write_states(fmt::format("{}.threads{}.csv", o.states, threads), rep.states);
    if (!o.frames.empty()) write_frames_csv(fmt::format("{}.threads{}.csv", o.frames, threads), rep, phase_names());
  }
  if (!phase_means.empty() && phase_means.front().first == 1 && phase_means.size() > 1) {
    json["serial_ms"] = print_serial_shares(phase_means, phase_means_total);
  }
  if (!o.json.empty()) {
    std::ofstream out(o.json, std::ios::trunc);
    if (!out) throw make_error("{}: cannot open for writing", o.json);
    out << json.dump(2) << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vkvio backend benchmark on recorded frontend output (no images)"};
  Options o;
  auto* rec = app.add_option("--record", o.record_dataset, "dataset to run the CPU frontend + backend on and record");
  auto* rep = app.add_option("--replay", o.replay_file, "recording to replay into the backend");
  rec->excludes(rep);
  app.add_option("--calib", o.calib, "calibration (Basalt JSON, EuRoC sensor.yaml, Kalibr)")->required();
  app.add_option("--config", o.config, "Basalt-style config JSON (frontend and backend keys)");
  app.add_option("--out", o.out, "--record: the recording to write");
  app.add_option("--max-frames", o.max_frames, "--record: stop after this many frames");
  app.add_option("--frontend-threads", o.frontend_threads, "--record: CPU frontend threads (0 = all)");
  app.add_option("--threads", o.threads, "--replay: TBB thread counts to measure, e.g. 1,2,16")->delimiter(',');
  app.add_option("--repeats", o.repeats, "--replay: runs per thread count (the median run is reported)")
      ->capture_default_str();
  app.add_option("--warmup-frames", o.warmup_frames, "--replay: frames with a pose left out of the statistics")
      ->capture_default_str();
  app.add_flag("--double", o.use_double, "double-precision estimator (default float, as Basalt)");
  app.add_option("--json", o.json, "--replay: write the results here");
  app.add_option("--trajectory", o.trajectory, "--replay: write PREFIX.threadsN.txt (TUM) per thread count");
  app.add_option("--states", o.states,
                 "--replay: write PREFIX.threadsN.csv per thread count: every frame's pose, velocity and biases");
  app.add_option("--frames", o.frames,
                 "--replay: write PREFIX.threadsN.csv per thread count: every timed frame's times, kind and phases");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!o.record_dataset.empty()) {
      if (o.out.empty()) throw vkvio::Error("--record needs --out FILE");
      record(o);
    } else if (!o.replay_file.empty()) {
      if (o.repeats < 1) throw vkvio::Error("--repeats must be at least 1");
      for (const int t : o.threads) {
        if (t < 1) throw vkvio::make_error("--threads {}: must be at least 1", t);
      }
      replay(o);
    } else {
      throw vkvio::Error("give --record DATASET --out FILE or --replay FILE");
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "backend_replay: {}\n", e.what());
    return 1;
  }
  return 0;
}
