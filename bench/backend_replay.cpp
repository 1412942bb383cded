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
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/backend/input_recording.hpp"
#include "vkvio/backend/sqrt_vio_estimator.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/trajectory_io.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace {

using namespace vkvio;

struct Options {
  std::string record_dataset;
  std::string replay_file;
  std::string calib;
  std::string config;
  std::string out;
  std::string json;
  std::string trajectory;
  std::vector<int> threads{1};
  int repeats = 3;
  int warmup_frames = 20;
  int frontend_threads = 0;
  std::size_t max_frames = SIZE_MAX;
};

backend::BackendConfig backend_config(const Options& o) {
  backend::BackendConfig c;
  if (!o.config.empty()) c = backend::load_backend_config(o.config);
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

struct Stat {
  double mean = 0, median = 0, p99 = 0, max = 0;
  static Stat of(std::vector<double> v) {
    Stat s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    s.median = v[v.size() / 2];
    s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
    s.max = v.back();
    return s;
  }
};

/// Phase names and their values of one frame, in print order.
std::vector<std::pair<const char*, double>> phases_of(const backend::FramePhaseTimes& t) {
  return {{"prepare", t.prepare_ms},
          {"triangulate", t.triangulate_ms},
          {"opt.linearize", t.optimize.linearize_ms},
          {"opt.reduce", t.optimize.reduce_ms},
          {"opt.solve", t.optimize.solve_ms},
          {"opt.update", t.optimize.update_ms},
          {"opt.cost", t.optimize.cost_ms},
          {"marg.linearize", t.marginalize_linearize_ms},
          {"marg.stack", t.marginalize_stack_ms},
          {"marg.qr", t.marginalize_qr_ms},
          {"marg.update", t.marginalize_update_ms},
          {"finish", t.finish_ms}};
}

struct RunResult {
  std::vector<double> add_frame_ms;           ///< frames after the warm-up
  std::vector<double> cpu_ms;                 ///< process CPU time of those add_frame calls
  std::vector<double> phase_sum_ms;           ///< per phase, summed over those frames
  std::vector<io::StampedPose> poses;
  double iterations = 0;
  double landmarks = 0;
  double observations = 0;
  int failures = 0;
};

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
      if (frame++ < warmup_frames) continue;
      out.add_frame_ms.push_back(ms);
      out.cpu_ms.push_back(cpu);
      out.iterations += pose->num_iterations;
      out.landmarks += pose->num_landmarks;
      out.observations += pose->num_observations;
      if (const backend::FramePhaseTimes* t = phase_times(*est)) {
        const auto phases = phases_of(*t);
        out.phase_sum_ms.resize(phases.size(), 0.0);
        for (std::size_t i = 0; i < phases.size(); ++i) out.phase_sum_ms[i] += phases[i].second;
      }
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
      const auto names = phases_of(backend::FramePhaseTimes{});
      fmt::print("  phases (ms per frame):");
      nlohmann::json pj;
      for (std::size_t i = 0; i < names.size(); ++i) {
        fmt::print(" {} {:.3f}", names[i].first, rep.phase_sum_ms[i] / n);
        pj[names[i].first] = rep.phase_sum_ms[i] / n;
      }
      fmt::print("\n");
      j["phases_ms"] = pj;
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
      io::write_trajectory(fmt::format("{}.threads{}.txt", o.trajectory, threads), rep.poses, io::TrajectoryFormat::Tum);
    }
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
  app.add_option("--json", o.json, "--replay: write the results here");
  app.add_option("--trajectory", o.trajectory, "--replay: write PREFIX.threadsN.txt (TUM) per thread count");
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
