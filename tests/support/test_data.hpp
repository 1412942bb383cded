// SPDX-License-Identifier: BSD-3-Clause
// Where tests find ../shared/data: $VKVIO_SHARED_DIR (the folder holding data/, tools/, ...),
// by default ../shared beside the repository. Tests that need it skip with the reason when absent.
// The end-to-end and rig tests (tests/) need none of it: they render their input with
// `vkvio simulate` from the repository's data/ (tests/support/simulate_cached.sh).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace vkvio::test {

inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("VKVIO_SHARED_DIR"); env != nullptr && *env != '\0') return env;
  return std::filesystem::path(VKVIO_SOURCE_DIR) / ".." / "shared";
}
inline std::filesystem::path shared_data_dir() { return shared_dir() / "data"; }
inline bool has_shared_data() { return std::filesystem::is_directory(shared_data_dir()); }

/// A fresh, empty temporary folder for one test, removed by the caller's fixture or left in /tmp.
inline std::filesystem::path make_temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("vkvio_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vkvio::test

/// Skips the current test, with the reason, when ../shared/data is not there.
#define VKVIO_REQUIRE_SHARED_DATA()                                                                \
  do {                                                                                             \
    if (!::vkvio::test::has_shared_data()) {                                                       \
      GTEST_SKIP() << "needs real data of ../shared/data (real EuRoC V1_01 or KITTI frames, or "   \
                      "calibrations, configs and ground truths not in data/), not found at "       \
                   << ::vkvio::test::shared_data_dir()                                             \
                   << " (set VKVIO_SHARED_DIR to the folder holding data/)";                      \
    }                                                                                              \
  } while (false)
