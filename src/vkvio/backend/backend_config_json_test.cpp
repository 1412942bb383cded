// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/backend_config_json.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_data.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

std::filesystem::path write_config(const std::string& name, const std::string& value0_body) {
  const auto dir = test::make_temp_dir("backend_config");
  const auto path = dir / name;
  std::ofstream(path) << "{\"value0\": {" << value0_body << "}}";
  return path;
}

std::string error_of(const std::filesystem::path& path) {
  try {
    load_backend_config(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// Upstream Basalt's and the Monado fork's configs, copied unchanged (data/config/README.md).
std::filesystem::path upstream_config(const char* name) { return test::repo_data_dir() / "config" / "upstream" / name; }

TEST(BackendConfigJson, ReadsBasaltsEurocConfig) {
  std::vector<std::string> warnings;
  const BackendConfig c = load_backend_config(upstream_config("basalt_euroc_config.json"), &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(c.max_states, 3);
  EXPECT_EQ(c.max_kfs, 7);
  EXPECT_EQ(c.min_frames_after_kf, 5);
  EXPECT_DOUBLE_EQ(c.new_kf_keypoints_thresh, 0.7);
  EXPECT_EQ(c.max_iterations, 7);
  EXPECT_DOUBLE_EQ(c.obs_std_dev_px, 0.5);
  EXPECT_DOUBLE_EQ(c.lm_lambda_initial, 1e-4);
  EXPECT_DOUBLE_EQ(c.init_bg_weight, 1e2);
  EXPECT_TRUE(c.marg_lost_landmarks);
}

TEST(BackendConfigJson, ReadsTheTumViAndMonadoForkConfigs) {
  std::vector<std::string> warnings;
  const BackendConfig tum = load_backend_config(upstream_config("basalt_tumvi_512_config.json"), &warnings);
  EXPECT_DOUBLE_EQ(tum.lm_lambda_initial, 1e-7);  // TUM-VI differs here
  const BackendConfig msd = load_backend_config(upstream_config("monadofork_msdmi_config.json"), &warnings);
  EXPECT_TRUE(msd.triangulate_with_all_cams);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

TEST(BackendConfigJson, SetsWhatItReadsAndWarnsAboutUnknownKeys) {
  std::vector<std::string> warnings;
  const auto path = write_config("c.json",
                                 "\"config.vio_max_kfs\": 5, \"config.vio_enforce_realtime\": true, "
                                 "\"config.vio_obs_std_dev\": 1, \"config.vio_fancy\": 1, "
                                 "\"config.optical_flow_levels\": 9");
  const BackendConfig c = load_backend_config(path, &warnings);
  EXPECT_EQ(c.max_kfs, 5);
  EXPECT_TRUE(c.enforce_realtime);
  EXPECT_DOUBLE_EQ(c.obs_std_dev_px, 1.0);
  EXPECT_EQ(c.max_states, 3);  // default kept
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("config.vio_fancy"), std::string::npos);
}

TEST(BackendConfigJson, ReadsTheImuGapModel) {
  std::vector<std::string> warnings;
  const auto path = write_config("gap.json",
                                 "\"config.vio_imu_gap_ms\": 20.5, \"config.vio_imu_gap_accel_std\": 4, "
                                 "\"config.vio_imu_gap_gyro_std\": 0.5");
  const BackendConfig c = load_backend_config(path, &warnings);
  EXPECT_EQ(c.imu_gap_ns, 20'500'000);
  EXPECT_DOUBLE_EQ(c.imu_gap_accel_std_m_s2, 4.0);
  EXPECT_DOUBLE_EQ(c.imu_gap_gyro_std_rad_s, 0.5);
  EXPECT_TRUE(warnings.empty());
  for (const char* bad : {"\"config.vio_imu_gap_ms\": 0", "\"config.vio_imu_gap_gyro_std\": -1"}) {
    try {
      (void)load_backend_config(write_config("bad_gap.json", bad), &warnings);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("bad_gap.json"), std::string::npos) << message;
      EXPECT_NE(message.find("vio_imu_gap"), std::string::npos) << message;
    }
  }
}

TEST(BackendConfigJson, ReadsTheImuIntegration) {
  std::vector<std::string> warnings;
  EXPECT_TRUE(BackendConfig{}.imu_midpoint);  // VkVIO's default; Basalt holds the end sample
  const BackendConfig c =
      load_backend_config(write_config("mid.json", "\"config.vio_imu_midpoint\": false"), &warnings);
  EXPECT_FALSE(c.imu_midpoint);
  EXPECT_TRUE(warnings.empty());
  EXPECT_NE(error_of(write_config("mid_bad.json", "\"config.vio_imu_midpoint\": 1")).find("vio_imu_midpoint"),
            std::string::npos);
}

TEST(BackendConfigJson, ReadsWhetherTriangulationExcludesThePriorsObservations) {
  std::vector<std::string> warnings;
  EXPECT_FALSE(BackendConfig{}.exclude_prior_observations);  // the default: Basalt's way (docs/accuracy.md)
  const BackendConfig c =
      load_backend_config(write_config("excl.json", "\"config.vio_exclude_prior_observations\": true"), &warnings);
  EXPECT_TRUE(c.exclude_prior_observations);
  EXPECT_TRUE(warnings.empty());
  EXPECT_NE(error_of(write_config("excl_bad.json", "\"config.vio_exclude_prior_observations\": 0"))
                .find("vio_exclude_prior_observations"),
            std::string::npos);
}

TEST(BackendConfigJson, ErrorsNameTheFileAndTheKey) {
  const auto wrong_type = write_config("t.json", "\"config.vio_max_kfs\": \"seven\"");
  EXPECT_NE(error_of(wrong_type).find("t.json: value0.\"config.vio_max_kfs\" = \"seven\" must be an integer"),
            std::string::npos)
      << error_of(wrong_type);
  const auto unsupported = write_config("u.json", "\"config.vio_linearization_type\": \"REL_SC\"");
  EXPECT_NE(error_of(unsupported).find("vio_linearization_type"), std::string::npos);
  const auto invalid = write_config("i.json", "\"config.vio_obs_std_dev\": -1");
  EXPECT_NE(error_of(invalid).find("i.json"), std::string::npos);
  EXPECT_NE(error_of(invalid).find("vio_obs_std_dev"), std::string::npos) << error_of(invalid);
  const auto dir = test::make_temp_dir("backend_config_bad");
  std::ofstream(dir / "bad.json") << "{ not json";
  EXPECT_NE(error_of(dir / "bad.json").find("not valid JSON"), std::string::npos);
  std::ofstream(dir / "flat.json") << "{\"config.vio_max_kfs\": 3}";
  EXPECT_NE(error_of(dir / "flat.json").find("value0"), std::string::npos);
  EXPECT_NE(error_of(dir / "missing.json").find("cannot open"), std::string::npos);
}

TEST(BackendConfigJson, LitePresetKeepsSixKeyframes) {
  BackendConfig c;
  apply_lite_preset(c);
  EXPECT_EQ(c.max_kfs, 6);
}

}  // namespace
}  // namespace vkvio::backend
