// SPDX-License-Identifier: BSD-3-Clause
// Kalibr's camchain(-imucam) YAML and the imu YAML beside it. The first byte picks the fuzzed
// file (0: camchain, 1: imu); the other stays valid.
#include "../fixtures.hpp"
#include "../fuzz_target.hpp"
#include "vkvio/io/calibration_io.hpp"

VKVIO_FUZZ_TARGET(kalibr_yaml) {
  namespace fz = vkvio::fuzz;
  const auto dir = fz::scratch_dir("kalibr_yaml");
  const auto [choice, rest] = fz::select(data, 2);
  fz::write_text(dir / "camchain-imucam-seq.yaml", fz::kalibr_camchain_yaml());
  fz::write_text(dir / "imu-seq.yaml", fz::kalibr_imu_yaml());
  fz::write_bytes(dir / (choice == 0 ? "camchain-imucam-seq.yaml" : "imu-seq.yaml"), rest);
  fz::expect_clean_errors([&] {
    const auto calibration = vkvio::io::load_calibration(dir / "camchain-imucam-seq.yaml");
    fz::exercise_calibration(calibration, dir);
  });
}
