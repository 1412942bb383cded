// SPDX-License-Identifier: BSD-3-Clause
// KITTI's calib_cam_to_cam.txt (raw drives: P_rect_0X, S_rect_0X) and calib.txt (odometry: P0,
// P1). The first byte picks the file name, and so the layout the reader expects.
#include "vkvio/io/kitti_calibration.hpp"
#include "../fixtures.hpp"
#include "../fuzz_target.hpp"

VKVIO_FUZZ_TARGET(kitti_calibration) {
  namespace fz = vkvio::fuzz;
  const auto dir = fz::scratch_dir("kitti_calibration");
  const auto [choice, rest] = fz::select(data, 2);
  const auto path = dir / (choice == 0 ? "calib_cam_to_cam.txt" : "calib.txt");
  fz::write_bytes(path, rest);
  fz::expect_clean_errors([&] {
    const auto calibration = vkvio::io::load_kitti_calibration(path);
    fz::exercise_calibration(calibration, dir);
  });
}
