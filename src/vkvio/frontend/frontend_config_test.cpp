// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/frontend_config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_data.hpp"
#include "test_rigs.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"

namespace vkvio::frontend {
namespace {

/// Upstream Basalt's and the Monado fork's configs, copied unchanged (data/config/README.md).
std::filesystem::path calib_dir() { return vkvio::test::repo_data_dir() / "config" / "upstream"; }

std::string error_of(const std::filesystem::path& path) {
  try {
    (void)load_frontend_config(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::filesystem::path write_json(const std::string& name, const std::string& text) {
  const auto dir = vkvio::test::make_temp_dir("frontend_config");
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

TEST(FrontendConfig, ReadsBasaltsEuRoCAndKittiConfigs) {
  std::vector<std::string> warnings;
  const FrontendConfig euroc = load_frontend_config(calib_dir() / "basalt_euroc_config.json", &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(euroc.detection_grid_size_px, 50);
  EXPECT_FLOAT_EQ(euroc.max_recovered_dist2_px2, 0.04f);
  EXPECT_EQ(euroc.patch_pattern, 51);
  EXPECT_EQ(euroc.max_iterations, 5);
  EXPECT_FLOAT_EQ(euroc.epipolar_error, 0.005f);
  EXPECT_EQ(euroc.pyramid_levels, 3);
  const FrontendConfig kitti = load_frontend_config(calib_dir() / "basalt_kitti_config.json", &warnings);
  EXPECT_EQ(kitti.detection_grid_size_px, 30);
  EXPECT_EQ(kitti.pyramid_levels, 4);
  EXPECT_FLOAT_EQ(kitti.epipolar_error, 0.001f);
  EXPECT_TRUE(warnings.empty());
}

TEST(FrontendConfig, ReadsTheMonadoForkKeys) {
  std::vector<std::string> warnings;
  const FrontendConfig msdmi = load_frontend_config(calib_dir() / "monadofork_msdmi_config.json", &warnings);
  EXPECT_FLOAT_EQ(msdmi.image_safe_radius_px, 472.0f);
  EXPECT_EQ(msdmi.detection_num_points_cell, 1);
  EXPECT_EQ(msdmi.detection_min_threshold, 5);
  EXPECT_EQ(msdmi.detection_max_threshold, 40);
  EXPECT_TRUE(msdmi.detection_nonoverlap);
  EXPECT_EQ(msdmi.matching_guess, MatchingGuess::ReprojectAverageDepth);
  EXPECT_DOUBLE_EQ(msdmi.matching_default_depth_m, 2.0);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

TEST(FrontendConfig, ReportsUnknownOpticalFlowKeysAndIgnoresOtherSections) {
  const auto path = write_json("unknown.json", R"({"value0": {"config.optical_flow_levels": 2,
      "config.optical_flow_fancy_mode": 3, "config.vio_max_states": 3, "config.mapper_use_lm": true}})");
  std::vector<std::string> warnings;
  const FrontendConfig config = load_frontend_config(path, &warnings);
  EXPECT_EQ(config.pyramid_levels, 2);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("config.optical_flow_fancy_mode"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("unknown.json"), std::string::npos) << warnings[0];
}

TEST(FrontendConfig, ReadsVkviosDuplicateTrackRadiusAndRefusesANegativeOne) {
  EXPECT_FLOAT_EQ(FrontendConfig{}.duplicate_track_radius_px, 1.0f);
  const auto off = write_json("off.json", R"({"value0": {"config.optical_flow_duplicate_track_radius": 0}})");
  std::vector<std::string> warnings;
  EXPECT_FLOAT_EQ(load_frontend_config(off, &warnings).duplicate_track_radius_px, 0.0f);
  EXPECT_TRUE(warnings.empty());
  const auto wide = write_json("wide.json", R"({"value0": {"config.optical_flow_duplicate_track_radius": 2.5}})");
  EXPECT_FLOAT_EQ(load_frontend_config(wide).duplicate_track_radius_px, 2.5f);
  const std::string negative =
      error_of(write_json("negative.json", R"({"value0": {"config.optical_flow_duplicate_track_radius": -1}})"));
  EXPECT_NE(negative.find("optical_flow_duplicate_track_radius"), std::string::npos) << negative;
}

TEST(FrontendConfig, BadFilesAndValuesNameTheFileAndKey) {
  EXPECT_NE(error_of("/nonexistent/config.json").find("/nonexistent/config.json"), std::string::npos);
  EXPECT_NE(error_of(write_json("broken.json", "{ not json")).find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of(write_json("novalue0.json", R"({"config": {}})")).find("value0"), std::string::npos);
  const std::string type = error_of(write_json("type.json", R"({"value0": {"config.optical_flow_levels": "three"}})"));
  EXPECT_NE(type.find("config.optical_flow_levels"), std::string::npos) << type;
  EXPECT_NE(type.find("integer"), std::string::npos) << type;
  const std::string pattern =
      error_of(write_json("pattern.json", R"({"value0": {"config.optical_flow_pattern": 53}})"));
  EXPECT_NE(pattern.find("optical_flow_pattern"), std::string::npos) << pattern;
  EXPECT_NE(pattern.find("pattern.json"), std::string::npos) << pattern;
  const std::string flow = error_of(write_json("flow.json", R"({"value0": {"config.optical_flow_type": "patch"}})"));
  EXPECT_NE(flow.find("frame_to_frame"), std::string::npos) << flow;
  const std::string guess =
      error_of(write_json("guess.json", R"({"value0": {"config.optical_flow_matching_guess_type": "X"}})"));
  EXPECT_NE(guess.find("SAME_PIXEL"), std::string::npos) << guess;
}

TEST(FrontendConfig, ValidateNamesTheField) {
  FrontendConfig config;
  EXPECT_NO_THROW(config.validate());
  config.detection_min_threshold = 50;  // above max 40
  try {
    config.validate();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("optical_flow_detection_max_threshold"), std::string::npos) << e.what();
  }
  config = FrontendConfig{};
  config.num_threads = -2;
  EXPECT_THROW(config.validate(), Error);
  config = FrontendConfig{};
  config.masks = {{MaskRect{0, 0, -1, 5}}};
  EXPECT_THROW(config.validate(), Error);
}

TEST(FrontendConfig, LitePreset) {
  FrontendConfig config;
  apply_lite_preset(config);
  EXPECT_EQ(config.detection_min_threshold, 20);
  EXPECT_EQ(config.detection_grid_size_px, 82);
  EXPECT_EQ(config.max_iterations, 3);
  EXPECT_NO_THROW(config.validate());
}

TEST(KeypointIds, CellThenDescendingScoreThenYThenX) {
  KeypointIdAllocator ids;
  std::vector<Keypoint> out;
  ids.assign({{2, 5, 5, 30}, {0, 9, 9, 10}, {0, 1, 1, 20}, {2, 4, 6, 30}, {2, 3, 5, 30}}, out);
  ASSERT_EQ(out.size(), 5u);
  const std::vector<std::pair<float, float>> expected = {{1, 1}, {9, 9}, {3, 5}, {5, 5}, {4, 6}};
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].id, i);
    EXPECT_EQ(out[i].px.x(), expected[i].first) << i;
    EXPECT_EQ(out[i].px.y(), expected[i].second) << i;
  }
  ids.assign({{0, 1, 1, 5}}, out);
  EXPECT_EQ(out.back().id, 5u);  // the counter continues, ids are never reused
}

std::vector<std::string> errors_against_rig(const FrontendConfig& config, bool force = false) {
  InputFindings out;
  check_frontend_config(config, test::pinhole_stereo_752x480(), "cfg.json", out);
  return out.errors(force);
}

TEST(FrontendConfigChecks, TheDefaultsFitTheRig) { EXPECT_TRUE(errors_against_rig(FrontendConfig{}).empty()); }

TEST(FrontendConfigChecks, ZeroPyramidLevelsIsAnErrorNamingFileAndKey) {
  // 0 levels: 132 points per frame in cam0 and 0 landmarks on EuRoC, exit 0 (measured on main).
  const std::string text = error_of(write_json("levels.json", R"({"value0": {"config.optical_flow_levels": 0}})"));
  EXPECT_NE(text.find("levels.json"), std::string::npos) << text;
  EXPECT_NE(text.find("optical_flow_levels = 0 is outside [1, 8]"), std::string::npos) << text;
}

TEST(FrontendConfigChecks, ACellLargerThanTheImageIsAnError) {
  FrontendConfig config;
  config.detection_grid_size_px = 1000;
  const auto errors = errors_against_rig(config, /*force=*/true);
  ASSERT_EQ(errors.size(), 2u);  // one per camera, not forcible
  EXPECT_NE(
      errors[0].find("cfg.json: value0.config.optical_flow_detection_grid_size = 1000 px is larger than camera 0's "
                     "752x480 image"),
      std::string::npos)
      << errors[0];
}

TEST(FrontendConfigChecks, APyramidDeeperThanTheImageIsAForcibleError) {
  FrontendConfig config;
  config.pyramid_levels = 6;  // 480 >> 6 = 7 px at the top
  const auto errors = errors_against_rig(config);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("optical_flow_levels = 6 shrinks camera 0's 752x480 image to 7 px"), std::string::npos)
      << errors[0];
  EXPECT_TRUE(errors_against_rig(config, /*force=*/true).empty());
}

TEST(FrontendConfigChecks, ABorderOrAMaskThatLeavesNothingIsAnError) {
  FrontendConfig config;
  config.detection_border_px = 240;
  EXPECT_EQ(errors_against_rig(config, true).size(), 2u);
  FrontendConfig masked;
  masked.masks = {{}, {MaskRect{0, 0, 752, 480}}};
  const auto errors = errors_against_rig(masked);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("covers all of camera 1's 752x480 image"), std::string::npos) << errors[0];
}

TEST(FrontendConfigChecks, ASafeRadiusUnderHalfACellIsAForcibleError) {
  FrontendConfig config;
  config.image_safe_radius_px = 20;
  const auto errors = errors_against_rig(config);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("optical_flow_image_safe_radius = 20 px"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace vkvio::frontend
