// SPDX-License-Identifier: BSD-3-Clause
// An ASL/EuRoC IMU stream (mav0/imu0/data.csv: timestamp [ns], gyro xyz, accel xyz) beside valid
// frames and ground truth.
#include "../fixtures.hpp"
#include "../fuzz_target.hpp"

VKVIO_FUZZ_TARGET(asl_imu_csv) { vkvio::fuzz::fuzz_asl_file("asl_imu_csv", "imu0/data.csv", data); }
