// SPDX-License-Identifier: BSD-3-Clause
// Short renders of a rig for the tests (tests/rigs/, tests/end_to_end/), made by the in-project simulator
// (`vkvio simulate`, through tests/support/simulate_cached.sh) and cached beside the test binary (a
// finished render is reused, and a lock serialises parallel test processes).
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

/// The simulator's inputs per rig (data/calib, data/trajectories, data/scenes): trajectories that
/// fit the scenes, the rig's cameras.
struct RigRecipe {
  const char* calibration;
  const char* trajectory;
  const char* scene;
  const char* extra;  ///< e.g. a camera subset
};

inline bool rig_recipe(const std::string& rig, RigRecipe& out) {
  static const std::map<std::string, RigRecipe> recipes = {
      {"euroc", {"basalt_euroc_ds_calib.json", "MH01_body.csv", "hall", ""}},
      // MH_04_difficult: its cameras pass 0.20-0.25 m from pillar c1 near 59 s.
      {"euroc_mh04", {"basalt_euroc_ds_calib.json", "MH04_body.csv", "hall", "--clearance 0.2"}},
      {"tumvi_512", {"basalt_tumvi_512_ds_calib.json", "V101_body.csv", "room", ""}},
      {"odysseyplus", {"monadofork_odysseyplus_kb4_calib.json", "V101_body.csv", "room", ""}},
      {"reverbg2", {"monadofork_reverbg2v2_calib.json", "V201_body.csv", "room", ""}},
      {"index", {"monadofork_msdmi_calib.json", "MH01_body.csv", "hall", ""}},
      {"hilti5", {"monadofork_hilti_ds_calib.json", "MH01_body.csv", "hall", ""}},
      {"hilti_opposite", {"monadofork_hilti_ds_calib.json", "V101_body.csv", "room", "--cams 3,4"}},
  };
  const auto it = recipes.find(rig);
  if (it == recipes.end()) return false;
  out = it->second;
  return true;
}

/// Renders (or reuses) `max_frames` frames of `rig` from `window` ("S,E" seconds after the first GT
/// sample) with `vkvio simulate` (edge supersampling, its default: a few seconds of CPU per 100
/// images). Returns the sequence folder, or an empty path and `why` on failure.
inline std::filesystem::path render_rig(const std::string& rig, const std::string& window, int max_frames,
                                        std::string& why) {
  namespace fs = std::filesystem;
  static std::map<std::tuple<std::string, std::string, int>, std::pair<fs::path, std::string>> cache;
  const auto key = std::make_tuple(rig, window, max_frames);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const fs::path out = rig_render_cache_dir();
    fs::create_directories(out);
    RigRecipe recipe{};
    fs::path dir;
    std::string error;
    const auto comma = window.find(',');
    if (!rig_recipe(rig, recipe)) {
      error = "no simulator recipe for rig " + rig;
    } else if (comma == std::string::npos) {
      error = "window '" + window + "' is not S,E";
    } else {
      const fs::path data = fs::path(VKVIO_SOURCE_DIR) / "data";
      const fs::path seq =
          out / fmt::format("{}_w{}-{}_f{}", rig, window.substr(0, comma), window.substr(comma + 1), max_frames);
      const fs::path listing = seq.string() + ".out";
      const std::string command = fmt::format(
          "bash '{}' '{}' '{}' --calib '{}' --trajectory '{}' --scene '{}' {} --t-start {} --t-end {} --max-frames {} "
          "--seed 1 --threads 2 > '{}' 2>&1",
          (fs::path(VKVIO_SOURCE_DIR) / "tests" / "support" / "simulate_cached.sh").string(), VKVIO_APP_PATH,
          seq.string(), (data / "calib" / recipe.calibration).string(),
          (data / "trajectories" / recipe.trajectory).string(),
          (data / "scenes" / (std::string(recipe.scene) + ".json")).string(), recipe.extra, window.substr(0, comma),
          window.substr(comma + 1), max_frames, listing.string());
      if (std::system(command.c_str()) != 0) {
        error = "simulate_cached.sh failed: " + read_text_file(listing);
      } else {
        dir = seq;
      }
    }
    it = cache.emplace(key, std::make_pair(dir, error)).first;
  }
  why = it->second.second;
  return it->second.first;
}

}  // namespace vkvio::test
