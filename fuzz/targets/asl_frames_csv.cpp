// SPDX-License-Identifier: BSD-3-Clause
// An ASL/EuRoC frame list (mav0/cam0/data.csv: timestamp [ns], file name) beside valid images,
// IMU and ground truth.
#include "../fixtures.hpp"
#include "../fuzz_target.hpp"

VKVIO_FUZZ_TARGET(asl_frames_csv) { vkvio::fuzz::fuzz_asl_file("asl_frames_csv", "cam0/data.csv", data); }
