// SPDX-License-Identifier: BSD-3-Clause
// The raw-sample entry points of the preintegration: static calibration first.
#include <algorithm>

#include "vkvio/backend/imu_preintegration.hpp"

namespace vkvio::backend {

ImuSample calibrate_sample(const camera::ImuCalibration& calib, const ImuSample& raw) {
  ImuSample s;
  s.t_ns = raw.t_ns;
  s.gyro_rad_s = calib.calibrate_gyro(raw.gyro_rad_s);
  s.accel_m_s2 = calib.calibrate_accel(raw.accel_m_s2);
  return s;
}

ImuPreintegration integrate_raw_between(const std::vector<ImuSample>& raw_samples, int64_t t0_ns, int64_t t1_ns,
                                        const Eigen::Vector3d& bias_gyro_lin, const Eigen::Vector3d& bias_accel_lin,
                                        const camera::ImuCalibration& calib) {
  // Only the samples the selection can touch are calibrated: (t0, t1] and the first one after t1.
  const auto by_time = [](int64_t t, const ImuSample& s) { return t < s.t_ns; };
  auto first = std::upper_bound(raw_samples.begin(), raw_samples.end(), t0_ns, by_time);
  auto last = std::upper_bound(first, raw_samples.end(), t1_ns, by_time);
  if (last != raw_samples.end()) ++last;
  std::vector<ImuSample> window;
  window.reserve(static_cast<std::size_t>(last - first));
  for (auto it = first; it != last; ++it) window.push_back(calibrate_sample(calib, *it));
  if (window.empty() && !raw_samples.empty()) {
    // Keep the error message of integrate_between naming where the IMU ends.
    window.push_back(raw_samples.back());
  }
  return integrate_between(window, t0_ns, t1_ns, bias_gyro_lin, bias_accel_lin, ImuNoise::from_calibration(calib));
}

}  // namespace vkvio::backend
