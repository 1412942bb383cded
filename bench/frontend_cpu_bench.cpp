// SPDX-License-Identifier: BSD-3-Clause
// Per-stage CPU frontend time per frame on the real EuRoC frames and the KITTI drive, images
// preloaded (decoding is not timed), for each thread count asked. Reports; never asserts.
//   frontend_cpu_bench [--shared ../shared] [--repeats 3] [--threads 1,0]
#include <fmt/core.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_host.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace {

using namespace vkvio;

struct Sequence {
  std::string name;
  std::filesystem::path dataset;
  std::filesystem::path calib;
  std::filesystem::path config;
};

struct StageSamples {
  std::vector<double> pyramid, tracking, detection, matching, total;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

using bench::cpu_name;
using bench::load_average_1min;
using bench::process_cpu_ms;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"CPU frontend benchmark: per-stage ms per frame, images preloaded"};
  std::string shared = (std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "shared").string();
  if (const char* env = std::getenv("VKVIO_SHARED_DIR")) shared = env;
  int repeats = 3;
  std::vector<int> threads = {1, 0};
  std::vector<std::string> only;
  app.add_option("--shared", shared, "Folder holding data/ (../shared)");
  app.add_option("--repeats", repeats, "Timed passes over each sequence (a fresh frontend each)");
  app.add_option("--threads", threads, "Thread counts to run (0 = all cores)")->delimiter(',');
  app.add_option("--only", only, "Run only these sequences (euroc, kitti)")->delimiter(',');
  CLI11_PARSE(app, argc, argv);

  const std::filesystem::path data = std::filesystem::path(shared) / "data";
  const std::vector<Sequence> sequences = {
      {"euroc", data / "euroc_v101_first95", data / "calib" / "basalt_euroc_ds_calib.json",
       data / "calib" / "basalt_euroc_config.json"},
      {"kitti", data / "kitti_raw_0001", data / "kitti_raw_0001" / "basalt_calib.json",
       data / "calib" / "basalt_kitti_config.json"},
  };
  try {
    fmt::print("frontend_cpu_bench  cpu=\"{}\" hardware_threads={} tbb_default_concurrency={} repeats={}\n", cpu_name(),
               std::thread::hardware_concurrency(), tbb::info::default_concurrency(), repeats);
    fmt::print(
        "| sequence | threads | frames | pyramid | tracking | detection | matching | total mean | total median | total "
        "p99 | CPU time | cam0 pts | load avg |\n");
    fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Sequence& seq : sequences) {
      if (!only.empty() && std::find(only.begin(), only.end(), seq.name) == only.end()) continue;
      const auto reader = io::open_dataset(seq.dataset);
      std::vector<FrameSet> frames;
      for (std::size_t i = 0; i < reader->frame_timestamps_ns().size(); ++i) frames.push_back(reader->load_frame(i));
      const camera::Calibration calib = io::load_calibration(seq.calib);
      for (int t : threads) {
        frontend::FrontendConfig config = frontend::load_frontend_config(seq.config);
        config.num_threads = t;
        StageSamples s;
        double cam0_points = 0;
        double cpu_ms = 0;
        for (int r = -1; r < repeats; ++r) {  // r = −1: warm-up pass, not recorded
          const double cpu_start = process_cpu_ms();
          const auto fe = frontend::make_frontend("cpu", config, calib);
          for (const FrameSet& frame : frames) {
            const FrameObservations obs = fe->process(frame);
            if (r < 0) continue;
            const FrontendStageTimes& st = fe->last_times();
            s.pyramid.push_back(st.pyramid_ms);
            s.tracking.push_back(st.tracking_ms);
            s.detection.push_back(st.detection_ms);
            s.matching.push_back(st.matching_ms);
            s.total.push_back(st.total_ms);
            cam0_points += static_cast<double>(obs.cams[0].size());
          }
          if (r >= 0) cpu_ms += process_cpu_ms() - cpu_start;
        }
        fmt::print(
            "| {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.1f} | {:.1f} "
            "|\n",
            seq.name, t == 0 ? fmt::format("all ({})", tbb::info::default_concurrency()) : std::to_string(t),
            frames.size(), mean(s.pyramid), mean(s.tracking), mean(s.detection), mean(s.matching), mean(s.total),
            percentile(s.total, 0.5), percentile(s.total, 0.99),
            cpu_ms / static_cast<double>(std::max<std::size_t>(1, s.total.size())),
            cam0_points / static_cast<double>(std::max<std::size_t>(1, s.total.size())), load_average_1min());
      }
    }
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
