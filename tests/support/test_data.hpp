// SPDX-License-Identifier: BSD-3-Clause
// Where tests find real data. The repository's data/ ships what nearly every test needs: real EuRoC
// V1_01 frames (data/euroc_v101_frames, real_euroc_dir()), calibrations, configs and trajectories.
// ../shared/data holds more (the real KITTI drive, which its licence keeps out of the repository):
// $VKVIO_SHARED_DIR (the folder holding data/, tools/, ...), by default ../shared beside the
// repository. The few tests that need it skip, naming what they need, when it is absent.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace vkvio::test {

inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("VKVIO_SHARED_DIR"); env != nullptr && *env != '\0') return env;
  return std::filesystem::path(VKVIO_SOURCE_DIR) / ".." / "shared";
}
inline std::filesystem::path shared_data_dir() { return shared_dir() / "data"; }
inline bool has_shared_data() { return std::filesystem::is_directory(shared_data_dir()); }

/// The repository's data/ folder (always there).
inline std::filesystem::path repo_data_dir() { return std::filesystem::path(VKVIO_SOURCE_DIR) / "data"; }
/// 12 real EuRoC V1_01 stereo frames (indices 21-32 of the sequence, the first with ground truth),
/// ASL layout with the IMU and ground-truth rows around them: data/README.md.
inline std::filesystem::path real_euroc_dir() { return repo_data_dir() / "euroc_v101_frames"; }
inline constexpr std::size_t kRealEurocFrames = 12;
/// ../shared's real KITTI raw drive 0001 (108 stereo frames, calibration text files).
inline std::filesystem::path shared_kitti_dir() { return shared_data_dir() / "kitti_raw_0001"; }

/// `dir`, emptied (or made): a test's folder that every run starts afresh.
inline std::filesystem::path make_fresh_dir(const std::filesystem::path& dir) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A fresh, empty temporary folder for one test, removed by the caller's fixture or left in /tmp.
inline std::filesystem::path make_temp_dir(const std::string& name) {
  return make_fresh_dir(std::filesystem::temp_directory_path() /
                        ("vkvio_test_" + name + "_" + std::to_string(::getpid())));
}

}  // namespace vkvio::test

/// Skips the current test, naming the data, when `folder` (a path under ../shared/data) is not there.
#define VKVIO_REQUIRE_SHARED(folder, what)                                                        \
  do {                                                                                            \
    if (!std::filesystem::exists(::vkvio::test::shared_data_dir() / (folder))) {                  \
      GTEST_SKIP() << "needs " << (what) << ": " << (::vkvio::test::shared_data_dir() / (folder)) \
                   << " not found (set VKVIO_SHARED_DIR to the folder holding data/)";            \
    }                                                                                             \
  } while (false)

/// Skips the current test when the real KITTI drive of ../shared is not there.
#define VKVIO_REQUIRE_REAL_KITTI()       \
  VKVIO_REQUIRE_SHARED("kitti_raw_0001", \
                       "the real KITTI raw drive 0001 images (CC BY-NC-SA 3.0, so not shipped in data/)")

/// Skips the current test when the 95 real EuRoC V1_01 frames of ../shared are not there (the
/// repository ships 12 of them: tests that need more frames than that).
#define VKVIO_REQUIRE_EUROC_95_FRAMES()      \
  VKVIO_REQUIRE_SHARED("euroc_v101_first95", \
                       "all 95 real EuRoC V1_01 frames (the repository ships 12 in data/euroc_v101_frames)")
