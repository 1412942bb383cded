// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/input_gate.hpp"

#include <fmt/core.h>

#include <string>

#include "vkvio/core/time.hpp"

namespace vkvio::odometry {
namespace {

/// " in <file>" when the IMU source is known.
std::string source_suffix(const std::string& source) { return source.empty() ? std::string() : " in " + source; }

}  // namespace

bool InputGate::accept_imu(const ImuSample& sample) {
  const std::size_t index = imu_count_++;
  const std::string source = source_suffix(config_.imu_source);
  if (!sample.gyro_rad_s.allFinite() || !sample.accel_m_s2.allFinite()) {
    ++rejected_imu_;
    emit_warning(
        config_.on_warning,
        fmt::format("IMU sample #{}{} (t_ns {}) is not finite (gyro {} {} {}, accel {} {} {}): rejected", index, source,
                    sample.t_ns, sample.gyro_rad_s.x(), sample.gyro_rad_s.y(), sample.gyro_rad_s.z(),
                    sample.accel_m_s2.x(), sample.accel_m_s2.y(), sample.accel_m_s2.z()));
    return false;
  }
  if (last_imu_t_ns_ != INT64_MIN && sample.t_ns <= last_imu_t_ns_) {
    ++rejected_imu_;
    emit_warning(config_.on_warning,
                 fmt::format("IMU sample #{}{} (t_ns {}) is not after the previous sample (t_ns {}): rejected", index,
                             source, sample.t_ns, last_imu_t_ns_));
    return false;
  }
  if (last_imu_t_ns_ != INT64_MIN && sample.t_ns - last_imu_t_ns_ > config_.imu_gap_warning_ns) {
    emit_warning(config_.on_warning,
                 fmt::format("IMU gap of {:.3f} s{}: no samples from t_ns {} to {} (before sample #{}): integrated "
                             "across it, no IMU-predicted keypoints across it",
                             ns_to_s(sample.t_ns - last_imu_t_ns_), source, last_imu_t_ns_, sample.t_ns, index));
    gaps_.record(last_imu_t_ns_, sample.t_ns);
  }
  last_imu_t_ns_ = sample.t_ns;
  return true;
}

bool InputGate::accept_frame(const FrameSet& frames) {
  if (last_frame_t_ns_ != INT64_MIN && frames.t_ns <= last_frame_t_ns_) {
    emit_warning(config_.on_warning,
                 fmt::format("frame #{} (t_ns {}) is not after the previous frame (t_ns {}): dropped",
                             frames.frame_index, frames.t_ns, last_frame_t_ns_));
    return false;
  }
  last_frame_t_ns_ = frames.t_ns;
  return true;
}

}  // namespace vkvio::odometry
