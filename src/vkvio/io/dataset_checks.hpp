// SPDX-License-Identifier: BSD-3-Clause
// Consistency checks between a dataset and what is used with it, and of the dataset's sensors
// against each other (IMU span vs image span, sampling rates that betray wrong time units).
#pragma once

#include <cstddef>
#include <string_view>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/input_findings.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

/// Throws vkvio::Error when the dataset and the calibration disagree: camera count ("dataset D has
/// 2 cameras, calibration C has 1") or a camera's resolution (naming the dataset's image file).
/// Calibration resolutions of 0×0 mean "unknown" and are not checked.
void check_against_calibration(const DatasetReader& reader, const camera::Calibration& calibration,
                               std::string_view calibration_name = "calibration");
/// The same checks, appended to `out` as errors instead of thrown.
void check_against_calibration(const DatasetReader& reader, const camera::Calibration& calibration,
                               std::string_view calibration_name, InputFindings& out);

/// Reads the PNG header of every image of every frame (no decoding) and throws naming the first
/// file whose size differs from its camera's first frame. Costs a file open per image.
void check_all_image_sizes(const DatasetReader& reader);

/// The frames [first, end) that lie inside the IMU's span: those the odometry can run.
struct ImuCoveredFrames {
  std::size_t first = 0;
  std::size_t end = 0;
  [[nodiscard]] std::size_t size() const { return end > first ? end - first : 0; }
};

/// IMU span vs image span. No IMU, or an IMU wholly before or after the images (a clock offset),
/// or fewer than 2 frames inside it: an error with both spans. An IMU that starts after the first
/// frame or ends before the last: a warning saying how many frames are left out at either end.
/// Gaps in the IMU longer than 0.5 s within the images' span: a warning. Returns the covered frames.
ImuCoveredFrames check_imu_coverage(const DatasetReader& reader, InputFindings& out);

/// Sampling rates that no camera or IMU has betray wrong time units (µs or ms read as ns): camera
/// frames closer than 1 ms or an IMU faster than 100 kHz is an error naming the file; an IMU rate
/// far from the calibration's value0.imu_update_rate is a warning (the noise is scaled by it).
/// Ground truth that does not overlap the frames is a warning (no ATE). `check_imu` false: the
/// frames only (a run of the frontend alone has no use for the IMU).
void check_sensor_rates(const DatasetReader& reader, const camera::Calibration& calibration,
                        std::string_view calibration_name, InputFindings& out, bool check_imu = true);

/// Measurement units: the median accelerometer magnitude of the samples within the frames must be
/// near gravity (about 1: in g, not m/s²; 0: no accelerometer), the median gyro magnitude a
/// plausible rate (above 20 rad/s: deg/s, not rad/s). Forcible errors naming the IMU file.
void check_imu_units(const DatasetReader& reader, InputFindings& out);

/// Median step of strictly increasing timestamps (0 when fewer than 2).
[[nodiscard]] int64_t median_step_ns(const std::vector<int64_t>& t_ns);

}  // namespace vkvio::io
