// SPDX-License-Identifier: BSD-3-Clause
// The files of a run directory that `vkvio report`, `table` and `bench` read back: frames.csv
// (first byte 0) and summary.json (first byte 1).
#include "vkvio/eval/run_files.hpp"
#include "../fuzz_target.hpp"

VKVIO_FUZZ_TARGET(run_files) {
  namespace fz = vkvio::fuzz;
  const auto dir = fz::scratch_dir("run_files");
  const auto [choice, rest] = fz::select(data, 2);
  if (choice == 0) {
    fz::write_bytes(dir / "frames.csv", rest);
    fz::expect_clean_errors([&] {
      const auto frames = vkvio::eval::read_frames_csv(dir / "frames.csv");
      (void)vkvio::eval::summarize_timing(frames, 1.0);
    });
  } else {
    fz::write_bytes(dir / "summary.json", rest);
    fz::expect_clean_errors([&] { (void)vkvio::eval::read_run_summary(dir / "summary.json"); });
  }
}
