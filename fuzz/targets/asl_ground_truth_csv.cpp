// SPDX-License-Identifier: BSD-3-Clause
// An ASL/EuRoC ground truth (mav0/state_groundtruth_estimate0/data.csv, 8 or 17+ columns) beside
// valid frames and IMU.
#include "../fixtures.hpp"
#include "../fuzz_target.hpp"

VKVIO_FUZZ_TARGET(asl_ground_truth_csv) {
  vkvio::fuzz::fuzz_asl_file("asl_ground_truth_csv", "state_groundtruth_estimate0/data.csv", data);
}
