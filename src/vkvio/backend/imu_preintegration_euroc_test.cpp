// SPDX-License-Identifier: BSD-3-Clause
// Preintegration of the real EuRoC V1_01 IMU against its (rebuilt) ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "vkvio/backend/imu_preintegration.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::backend {
namespace {

using Vec3 = Eigen::Vector3d;

struct GtPose {
  int64_t t_ns;
  Vec3 p;
  Eigen::Quaterniond q;
};

/// Rows of a comma-separated file of numbers, '#' lines skipped; the first column as int64 ns.
std::vector<std::vector<double>> read_csv(const std::filesystem::path& path, std::vector<int64_t>& t_ns_out) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string field;
    std::getline(ss, field, ',');
    t_ns_out.push_back(std::stoll(field));
    std::vector<double> values;
    while (std::getline(ss, field, ',')) values.push_back(std::stod(field));
    rows.push_back(values);
  }
  return rows;
}

struct Percentiles {
  double median, p90, max;
};
Percentiles percentiles(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[v.size() * 9 / 10], v.back()};
}

/// Static calibration of Basalt's EuRoC calibration file; its M matrices are zero, so the
/// calibrated sample is raw − bias.
void load_euroc_biases(Vec3& accel_bias, Vec3& gyro_bias) {
  std::ifstream in(test::repo_data_dir() / "calib" / "basalt_euroc_ds_calib.json");
  const nlohmann::json calib = nlohmann::json::parse(in).at("value0");
  const auto& a = calib.at("calib_accel_bias");
  const auto& g = calib.at("calib_gyro_bias");
  for (std::size_t i = 3; i < a.size(); ++i) ASSERT_EQ(a[i].get<double>(), 0.0);
  for (std::size_t i = 3; i < g.size(); ++i) ASSERT_EQ(g[i].get<double>(), 0.0);
  accel_bias = Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  gyro_bias = Vec3(g[0].get<double>(), g[1].get<double>(), g[2].get<double>());
}

TEST(ImuPreintegrationEuroc, RealV101WindowsStayWithinTheGroundTruthMismatch) {
  // The whole V1_01 IMU and ground truth (the files of ../shared's euroc_v101_first95/mav0, copied).
  const auto trajectories = test::repo_data_dir() / "trajectories";
  Vec3 accel_bias, gyro_bias;
  load_euroc_biases(accel_bias, gyro_bias);

  std::vector<int64_t> imu_t;
  const auto imu_rows = read_csv(trajectories / "V101_imu.csv", imu_t);
  std::vector<ImuSample> imu;
  for (std::size_t i = 0; i < imu_rows.size(); ++i) {
    const auto& r = imu_rows[i];
    imu.push_back({imu_t[i], Vec3(r[0], r[1], r[2]) - gyro_bias, Vec3(r[3], r[4], r[5]) - accel_bias});
  }
  std::vector<int64_t> gt_t;
  const auto gt_rows = read_csv(trajectories / "V101_body.csv", gt_t);
  std::vector<GtPose> gt;
  for (std::size_t i = 0; i < gt_rows.size(); ++i) {
    const auto& r = gt_rows[i];
    gt.push_back({gt_t[i], Vec3(r[0], r[1], r[2]), Eigen::Quaterniond(r[3], r[4], r[5], r[6]).normalized()});
  }
  ASSERT_GT(gt.size(), 2000u);
  ASSERT_GT(imu.size(), 20000u);

  // The GT has poses only (20 Hz): velocity by central differences.
  const auto velocity = [&](std::size_t i) {
    return Vec3((gt[i + 1].p - gt[i - 1].p) / ns_to_s(gt[i + 1].t_ns - gt[i - 1].t_ns));
  };
  const auto state = [&](std::size_t i) {
    ImuState<double> s;
    s.t_ns = gt[i].t_ns;
    s.T_world_imu = SE3d(gt[i].q, gt[i].p);
    s.v_world_imu = velocity(i);
    return s;
  };
  const ImuNoise noise;  // the covariance plays no part here
  const Vec3 gravity(0, 0, -9.81);

  // This GT disagrees with the real IMU (shared/tools/semisynth README, "real-IMU caveat"): about
  // 1.8° of rotation, whose gravity leak is 9.81·sin(1.8°) ≈ 0.31 m/s², and an accelerometer
  // offset of ≈ 0.33 m/s² beyond Basalt's calibration bias; that README measures 0.86 m median
  // drift over 2 s windows, i.e. an effective constant specific-force error e ≈ 0.43 m/s². Such an
  // error gives ½·e·T² of position and e·T of velocity error, so the bounds use e = 0.6 m/s² for
  // medians and 1.0 m/s² for the worst window. A wrong sign, frame or time step in the
  // preintegration costs metres over 1 s instead.
  constexpr double kMedianAccelError = 0.6;
  constexpr double kWorstAccelError = 1.0;
  double median_position_err[2] = {0, 0};
  for (const int window_steps : {10, 20}) {  // 0.5 s and 1 s at 20 Hz
    std::vector<double> position_err, velocity_err, rotation_err_deg;
    for (std::size_t i = 1; i + window_steps + 1 < gt.size(); i += 10) {
      const std::size_t j = i + window_steps;
      // Only windows the GT covers without gaps (its rows are 50 ms apart).
      if (gt[j + 1].t_ns - gt[i - 1].t_ns > (window_steps + 2) * 51'000'000LL) continue;
      const ImuState<double> s0 = state(i);
      const ImuState<double> s1 = state(j);
      const ImuState<double> predicted =
          integrate_between(imu, s0.t_ns, s1.t_ns, Vec3::Zero(), Vec3::Zero(), noise).predict(s0, gravity);
      position_err.push_back((predicted.T_world_imu.translation() - s1.T_world_imu.translation()).norm());
      velocity_err.push_back((predicted.v_world_imu - s1.v_world_imu).norm());
      rotation_err_deg.push_back((predicted.T_world_imu.so3() * s1.T_world_imu.so3().inverse()).log().norm() * 180.0 /
                                 M_PI);
    }
    ASSERT_GT(position_err.size(), 250u);
    const Percentiles p = percentiles(position_err);
    const Percentiles v = percentiles(velocity_err);
    const Percentiles r = percentiles(rotation_err_deg);
    std::printf(
        "V1_01 %.1f s windows (%zu): position median %.3f p90 %.3f max %.3f m | velocity median %.3f p90 "
        "%.3f max %.3f m/s | rotation median %.2f p90 %.2f max %.2f deg\n",
        window_steps * 0.05, position_err.size(), p.median, p.p90, p.max, v.median, v.p90, v.max, r.median, r.p90,
        r.max);
    const double T = window_steps * 0.05;
    EXPECT_LT(p.median, 0.5 * kMedianAccelError * T * T);
    EXPECT_LT(p.max, 0.5 * kWorstAccelError * T * T);
    EXPECT_LT(v.median, kMedianAccelError * T);
    EXPECT_LT(v.max, kWorstAccelError * T);
    // The 1.8° offset is mostly about body z (yaw), which the IMU cannot see; what is left is the
    // gyro's inconsistency with the GT: allow 1°/s median and 2°/s in the worst window.
    EXPECT_LT(r.median, 1.0 * T);
    EXPECT_LT(r.max, 2.0 * T);
    median_position_err[window_steps == 10 ? 0 : 1] = p.median;
  }
  // A constant error source grows the position error with T²: doubling the window gives ≈ 4×.
  EXPECT_NEAR(median_position_err[1] / median_position_err[0], 4.0, 1.0);
}

}  // namespace
}  // namespace vkvio::backend
