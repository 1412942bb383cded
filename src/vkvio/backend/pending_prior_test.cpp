// SPDX-License-Identifier: BSD-3-Clause
// PendingPrior: the marginalisation's QR as a task, installed by a task beside the caller's work.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <random>
#include <thread>
#include <vector>

#include "vkvio/backend/marginalization.hpp"
#include "vkvio/backend/window_marginalizer.hpp"

namespace vkvio::backend {
namespace {

using MatXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;

// A keyframe marginalisation's size: thousands of rows, so the QR's reflections run in parallel.
MatXf random_stacked(int rows, int cols) {
  std::mt19937 rng(7);
  std::normal_distribution<float> normal(0.f, 1.f);
  MatXf m(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) m(r, c) = normal(rng);
  }
  return m;
}

// SqrtVioEstimator::add_frame's pattern: the QR runs as a task, a side task installs the prior
// (waiting for the QR) while the caller works on. A thread that runs the QR and, waiting for its
// reflection chunks, picks up that side task would wait beneath itself for ever: on a 16-core host
// it did within the first 400 frames of V1_01. Many threads (more than this machine's cores: the
// scheduler still interleaves them) and many repetitions give the interleaving its chances.
TEST(PendingPriorTest, InstallFromATaskBesideTheQrFinishes) {
  constexpr int kThreads = 3;  // the caller, the QR's thread, one more to steal its chunks
  constexpr int kRepetitions = 200;
  constexpr int kKeep = 15, kMarg = 120;
  const MatXf stacked = random_stacked(2400, kMarg + kKeep + 1);
  std::vector<int> marg_cols, keep_cols;
  for (int c = 0; c < kMarg; ++c) marg_cols.push_back(c);
  for (int c = 0; c < kKeep; ++c) keep_cols.push_back(kMarg + c);
  const SqrtPrior<float> expected = marginalize_sqrt<float>(stacked, marg_cols, keep_cols);

  std::promise<int> finished;
  std::future<int> done = finished.get_future();
  std::thread runner([&] {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, kThreads);
    tbb::task_arena arena(kThreads);
    int same = 0;
    arena.execute([&] {
      for (int rep = 0; rep < kRepetitions; ++rep) {
        SlidingWindow<float> window;
        window.frame_states[0] = StateVar<float>{};
        PendingPrior<float> pending;
        pending.start(stacked, marg_cols, keep_cols);
        // The window's bookkeeping, while the QR starts on another thread and its chunks spread.
        std::this_thread::sleep_for(std::chrono::microseconds(300));
        tbb::task_group side;
        double wait_ms = 0, update_ms = 0;
        side.run([&] { pending.install(window, &wait_ms, &update_ms); });
        std::this_thread::sleep_for(std::chrono::milliseconds(1));  // the caller's estimate
        side.wait();
        if (window.prior.J == expected.J && window.prior.r == expected.r) ++same;
      }
    });
    finished.set_value(same);
  });
  if (done.wait_for(std::chrono::seconds(30)) != std::future_status::ready) {
    std::fprintf(stderr, "PendingPriorTest: install() beside the QR did not finish in 30 s (deadlock)\n");
    std::fflush(stderr);
    std::_Exit(1);
  }
  runner.join();
  EXPECT_EQ(done.get(), kRepetitions);  // and the prior is the QR's, bit for bit, every time
}

}  // namespace
}  // namespace vkvio::backend
