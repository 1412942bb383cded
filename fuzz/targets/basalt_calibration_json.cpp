// SPDX-License-Identifier: BSD-3-Clause
// Basalt's calibration JSON ("value0": T_imu_cam, intrinsics of every model, IMU noise).
#include "../fixtures.hpp"
#include "../fuzz_target.hpp"
#include "vkvio/io/calibration_io.hpp"

VKVIO_FUZZ_TARGET(basalt_calibration_json) {
  const auto dir = vkvio::fuzz::scratch_dir("basalt_calibration_json");
  vkvio::fuzz::write_bytes(dir / "calib.json", data);
  vkvio::fuzz::expect_clean_errors([&] {
    const auto calibration = vkvio::io::load_basalt_calibration_json(dir / "calib.json");
    vkvio::fuzz::exercise_calibration(calibration, dir);
  });
}
