// SPDX-License-Identifier: BSD-3-Clause
// Valid files the targets place beside the fuzzed one, so that each input reaches the parser it
// is meant for (e.g. a fuzzed imu0/data.csv next to a valid cam0/data.csv), and checks that use
// what a parser accepted.
#pragma once

#include <filesystem>
#include <span>
#include <string_view>

#include "vkvio/camera/calibration.hpp"

namespace vkvio::fuzz {

/// An ASL/EuRoC sequence under `root`: mav0/cam0 and cam1 with kFixtureFrames 16x12 PNGs named
/// by their timestamps, a 200 Hz imu0/data.csv spanning them and an 8-column ground truth.
void write_asl_fixture(const std::filesystem::path& root);
inline constexpr int kFixtureFrames = 3;

/// The fixture's files, also the corpus seeds' content.
std::string_view asl_frames_csv();
std::string_view asl_imu_csv();
std::string_view asl_ground_truth_csv();
std::string_view euroc_camera_yaml();
std::string_view euroc_imu_yaml();
std::string_view kalibr_camchain_yaml();
std::string_view kalibr_imu_yaml();

/// Projects and unprojects a few points through every camera of an accepted calibration (its
/// parameters came from the input) and checks that writing it as Basalt JSON reads back.
void exercise_calibration(const camera::Calibration& calibration, const std::filesystem::path& scratch);

}  // namespace vkvio::fuzz

namespace vkvio::fuzz {
/// Writes `data` as `relative_file` of the target's ASL fixture and opens the sequence the way
/// `vkvio info` and `vkvio run` do (summary, image sizes, first frame decoded).
void fuzz_asl_file(std::string_view target, const std::filesystem::path& relative_file, std::span<const uint8_t> data);
}  // namespace vkvio::fuzz
