// SPDX-License-Identifier: BSD-3-Clause
// Trajectory files as `vkvio eval` reads them. The first byte picks the format (0: detected,
// 1: TUM, 2: EuRoC CSV, 3: KITTI, timed by the frame index); an accepted trajectory must survive a
// write and read back in its format.
#include <fmt/format.h>

#include "../fuzz_target.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/trajectory_io.hpp"

VKVIO_FUZZ_TARGET(trajectory) {
  namespace fz = vkvio::fuzz;
  namespace io = vkvio::io;
  const auto dir = fz::scratch_dir("trajectory");
  const auto [choice, rest] = fz::select(data, 4);
  const io::TrajectoryFormat formats[] = {io::TrajectoryFormat::Auto, io::TrajectoryFormat::Tum,
                                          io::TrajectoryFormat::Euroc, io::TrajectoryFormat::Kitti};
  const io::TrajectoryFormat format = formats[choice];
  const auto path = dir / "trajectory.txt";
  fz::write_bytes(path, rest);
  fz::expect_clean_errors([&] {
    const io::Trajectory trajectory = io::read_trajectory(path, format);
    const io::TrajectoryFormat written =
        format == io::TrajectoryFormat::Auto ? io::detect_trajectory_format(path) : format;
    if (trajectory.poses.empty()) throw fz::ContractViolation("a trajectory without poses was accepted");
    const auto copy = dir / "written.txt";
    io::write_trajectory(copy, trajectory.poses, written);
    try {
      (void)io::read_trajectory(copy, written);
    } catch (const vkvio::Error& error) {
      throw fz::ContractViolation(fmt::format("an accepted trajectory does not read back: {}", error.what()));
    }
  });
}
