// SPDX-License-Identifier: BSD-3-Clause
// Short semisynth renders of a rig for the tests of tests/rigs/, made by scripts/render_rigs.sh and
// cached beside the test binary (the script reuses a finished render and serialises parallel test
// processes with a lock).
#pragma once

#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "test_data.hpp"

namespace vkvio::test {

inline std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Where renders are cached: beside the test binary, in the build tree.
inline std::filesystem::path rig_render_cache_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::temp_directory_path() : exe.parent_path()) / "rig_renders";
}

/// Renders (or reuses) `max_frames` frames of `rig` from `window` ("S,E" seconds after the first GT
/// sample) at 1×1 supersampling (the tests' budget: a few seconds of CPU per 100 images).
/// Returns the sequence folder, or an empty path and `why` on failure.
inline std::filesystem::path render_rig(const std::string& rig, const std::string& window, int max_frames,
                                        std::string& why) {
  namespace fs = std::filesystem;
  static std::map<std::tuple<std::string, std::string, int>, std::pair<fs::path, std::string>> cache;
  const auto key = std::make_tuple(rig, window, max_frames);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const fs::path out = rig_render_cache_dir();
    fs::create_directories(out);
    const fs::path listing = out / fmt::format("{}_{}_{}.out", rig, window, max_frames);
    const std::string command = fmt::format(
        "VKVIO_SHARED_DIR='{}' bash '{}' '{}' --rig {} --window {} --max-frames {} --ss 1 > '{}' 2>&1",
        shared_dir().string(), (fs::path(VKVIO_SOURCE_DIR) / "scripts" / "render_rigs.sh").string(), out.string(), rig,
        window, max_frames, listing.string());
    fs::path dir;
    std::string error;
    if (std::system(command.c_str()) != 0) {
      error = "render_rigs.sh failed: " + read_text_file(listing);
    } else {
      std::istringstream lines(read_text_file(listing));
      const std::string prefix = "RIG " + rig + " ";
      for (std::string line; std::getline(lines, line);) {
        if (line.rfind(prefix, 0) == 0) dir = line.substr(prefix.size());
      }
      if (dir.empty()) error = "render_rigs.sh printed no folder: " + read_text_file(listing);
    }
    it = cache.emplace(key, std::make_pair(dir, error)).first;
  }
  why = it->second.second;
  return it->second.first;
}

}  // namespace vkvio::test
