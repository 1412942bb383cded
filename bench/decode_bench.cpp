// SPDX-License-Identifier: BSD-3-Clause
// How fast the reader alone delivers frames: io::FrameStream over a dataset (PNG folders, KITTI,
// ROS bags) with each decode thread count asked, nothing else running, every frame taken at once.
// A run's FPS can only reach this figure; `vkvio run` and `vkvio bench` decode with
// io::default_decode_threads() unless told otherwise. Reports; never asserts.
//   decode_bench DATASET [--threads 1,2,4] [--max-frames N] [--repeats 2]
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "bench_host.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"

namespace {

using namespace vkvio;

using bench::load_average_1min;
using bench::process_cpu_ms;

struct Pass {
  double wall_s = 0;
  double cpu_ms = 0;
  std::size_t frames = 0;
};

Pass decode_all(const io::DatasetReader& reader, std::size_t threads, std::size_t max_frames) {
  io::FrameStreamOptions options;
  options.decode_threads = threads;
  options.max_frames = max_frames;
  Pass pass;
  const double cpu0 = process_cpu_ms();
  const auto t0 = std::chrono::steady_clock::now();
  io::FrameStream stream(reader, options);
  while (stream.next()) ++pass.frames;
  pass.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pass.cpu_ms = process_cpu_ms() - cpu0;
  return pass;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reader benchmark: frames per second of io::FrameStream alone, per decode thread count"};
  std::string dataset;
  std::vector<std::size_t> threads = {1, 2, 4};
  std::size_t max_frames = 600;
  int repeats = 2;
  app.add_option("DATASET", dataset, "Dataset folder or bag (any format vkvio reads)")->required();
  app.add_option("--threads", threads, "Decode thread counts (0 = automatic)")->delimiter(',');
  app.add_option("--max-frames", max_frames, "Frames per pass (0: all)");
  app.add_option("--repeats", repeats, "Passes per thread count; the fastest is reported");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto reader = io::open_dataset(dataset);
    const std::size_t frames = max_frames == 0 ? reader->frame_timestamps_ns().size() : max_frames;
    fmt::print("decode_bench {}: {} cameras, {} frames per pass, hardware threads {}, automatic {}, load {:.2f}\n",
               dataset, reader->info().num_cameras, std::min(frames, reader->frame_timestamps_ns().size()),
               std::thread::hardware_concurrency(), io::default_decode_threads(), load_average_1min());
    (void)decode_all(*reader, 1, std::min<std::size_t>(frames, 20));  // page cache and allocator warm
    fmt::print("{:>8} {:>10} {:>12} {:>14}\n", "threads", "FPS", "ms/frame", "CPU ms/frame");
    for (const std::size_t t : threads) {
      Pass best;
      for (int r = 0; r < std::max(1, repeats); ++r) {
        const Pass pass = decode_all(*reader, t, frames);
        if (best.frames == 0 || pass.wall_s < best.wall_s) best = pass;
      }
      const double n = static_cast<double>(std::max<std::size_t>(best.frames, 1));
      fmt::print("{:>8} {:>10.1f} {:>12.3f} {:>14.3f}\n", t == 0 ? io::default_decode_threads() : t, n / best.wall_s,
                 best.wall_s * 1e3 / n, best.cpu_ms / n);
    }
    fmt::print("load after {:.2f}\n", load_average_1min());
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
