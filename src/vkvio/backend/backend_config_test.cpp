// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/backend_config.hpp"

#include <gtest/gtest.h>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

std::string validate_message(const BackendConfig& config) {
  try {
    config.validate();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BackendConfig, DefaultsAreBasaltsEurocValuesAndValid) {
  const BackendConfig c;
  EXPECT_EQ(c.max_states, 3);
  EXPECT_EQ(c.max_kfs, 7);
  EXPECT_EQ(c.min_frames_after_kf, 5);
  EXPECT_DOUBLE_EQ(c.new_kf_keypoints_thresh, 0.7);
  EXPECT_EQ(c.max_iterations, 7);
  EXPECT_DOUBLE_EQ(c.obs_std_dev_px, 0.5);
  EXPECT_DOUBLE_EQ(c.obs_huber_thresh_px, 1.0);
  EXPECT_DOUBLE_EQ(c.lm_lambda_initial, 1e-4);
  EXPECT_FALSE(c.use_double);
  EXPECT_EQ(validate_message(c), "");
}

TEST(BackendConfig, ValidateNamesTheBadField) {
  BackendConfig c;
  c.obs_std_dev_px = 0;
  EXPECT_NE(validate_message(c).find("vio_obs_std_dev"), std::string::npos);
  c = BackendConfig{};
  c.max_states = 1;
  EXPECT_NE(validate_message(c).find("vio_max_states"), std::string::npos);
  c = BackendConfig{};
  c.lm_lambda_max = c.lm_lambda_min;
  EXPECT_NE(validate_message(c).find("vio_lm_lambda_max"), std::string::npos);
}

}  // namespace
}  // namespace vkvio::backend
