// SPDX-License-Identifier: BSD-3-Clause
// EuRoC's sensor.yaml files (mav0/camN/sensor.yaml, mav0/imu0/sensor.yaml). The first byte picks
// the fuzzed file (0: cam0, 1: cam1, 2: imu0); the other two stay valid.
#include "../fixtures.hpp"
#include "../fuzz_target.hpp"
#include "vkvio/io/calibration_io.hpp"

VKVIO_FUZZ_TARGET(euroc_sensor_yaml) {
  namespace fz = vkvio::fuzz;
  const auto mav0 = fz::scratch_dir("euroc_sensor_yaml") / "mav0";
  const auto [choice, rest] = fz::select(data, 3);
  fz::write_text(mav0 / "cam0" / "sensor.yaml", fz::euroc_camera_yaml());
  fz::write_text(mav0 / "cam1" / "sensor.yaml", fz::euroc_camera_yaml());
  fz::write_text(mav0 / "imu0" / "sensor.yaml", fz::euroc_imu_yaml());
  const char* fuzzed[] = {"cam0/sensor.yaml", "cam1/sensor.yaml", "imu0/sensor.yaml"};
  fz::write_bytes(mav0 / fuzzed[choice], rest);
  fz::expect_clean_errors([&] {
    const auto calibration = vkvio::io::load_calibration(mav0);
    fz::exercise_calibration(calibration, mav0.parent_path());
  });
}
