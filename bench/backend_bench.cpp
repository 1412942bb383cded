// SPDX-License-Identifier: BSD-3-Clause
// Backend benchmark on the simulated landmark world (no images): wall time of add_frame per frame
// (mean / median / p99), with the window's landmark and observation counts beside it, and the ATE.
// Reports only; never asserts.
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <numeric>
#include <thread>
#include <vector>

#include "vkvio/backend/simulated_world.hpp"
#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/core/time.hpp"

namespace {

/// CPU time of the whole process (all threads), ms: on a loaded shared machine this moves much
/// less than wall time.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vkvio backend benchmark on a simulated landmark world"};
  vkvio::backend::SimulatedWorldConfig world_cfg;
  bool use_double = false;
  int threads = 1;
  int warmup_frames = 20;
  app.add_option("--duration-s", world_cfg.duration_s, "simulated sequence length")->capture_default_str();
  app.add_option("--points", world_cfg.num_points, "3-D points in the room")->capture_default_str();
  app.add_option("--threads", threads, "TBB threads (Basalt's reference figure is 1 thread)")->capture_default_str();
  app.add_option("--warmup-frames", warmup_frames, "frames left out of the statistics")->capture_default_str();
  app.add_flag("--double", use_double, "double-precision estimator (default float, as Basalt)");
  CLI11_PARSE(app, argc, argv);

  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const vkvio::backend::SimulatedWorld world = vkvio::backend::make_simulated_world(world_cfg);
  vkvio::backend::BackendConfig config;
  config.use_double = use_double;
  const auto estimator = vkvio::backend::make_vio_estimator(config, world.calib);

  std::vector<double> ms;
  std::vector<double> cpu_ms;
  std::vector<double> landmarks;
  std::vector<double> observations;
  std::vector<double> iterations;
  Eigen::Matrix3Xd est(3, static_cast<Eigen::Index>(world.frames.size()));
  Eigen::Matrix3Xd gt(3, static_cast<Eigen::Index>(world.frames.size()));
  Eigen::Index n = 0;
  std::size_t next_imu = 0;
  for (std::size_t f = 0; f < world.frames.size(); ++f) {
    const int64_t t_ns = world.frames[f].t_ns;
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= t_ns) estimator->add_imu(world.imu[next_imu++]);
    if (next_imu < world.imu.size()) estimator->add_imu(world.imu[next_imu++]);
    const double cpu_start = process_cpu_ms();
    vkvio::Stopwatch watch;
    const auto e = estimator->add_frame(world.frames[f]);
    const double elapsed = watch.elapsed_ms();
    const double cpu_elapsed = process_cpu_ms() - cpu_start;
    if (!e) continue;
    est.col(n) = e->T_world_imu.translation();
    gt.col(n) = world.T_world_imu_true[f].translation();
    ++n;
    if (static_cast<int>(f) < warmup_frames) continue;
    ms.push_back(elapsed);
    cpu_ms.push_back(cpu_elapsed);
    landmarks.push_back(e->num_landmarks);
    observations.push_back(e->num_observations);
    iterations.push_back(e->num_iterations);
  }
  const Eigen::Matrix4d T = Eigen::umeyama(est.leftCols(n), gt.leftCols(n), false);
  const Eigen::Matrix3Xd aligned = (T.topLeftCorner<3, 3>() * est.leftCols(n)).colwise() + T.topRightCorner<3, 1>();
  const double ate = std::sqrt((aligned - gt.leftCols(n)).colwise().squaredNorm().mean());

  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const auto pct = [&](double p) {
    return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(p * sorted.size()))];
  };
  fmt::print("backend_bench  estimator={} threads={} frames={} warmup={} hardware_threads={}\n",
             use_double ? "double" : "float", threads, ms.size(), warmup_frames, std::thread::hardware_concurrency());
  fmt::print("  add_frame  mean {:.2f} ms  median {:.2f} ms  p99 {:.2f} ms  max {:.2f} ms\n", mean(ms), pct(0.5),
             pct(0.99), sorted.back());
  fmt::print("  cpu time   mean {:.2f} ms per frame (process CPU clock, all threads)\n", mean(cpu_ms));
  fmt::print(
      "  window     {:.0f} landmarks  {:.0f} observations  (means; max {:.0f} / {:.0f})  {:.1f} iterations/frame\n",
      mean(landmarks), mean(observations), *std::max_element(landmarks.begin(), landmarks.end()),
      *std::max_element(observations.begin(), observations.end()), mean(iterations));
  fmt::print("  ATE        {:.4f} m (SE(3)-aligned RMSE over {} frames)\n", ate, n);
  return 0;
}
