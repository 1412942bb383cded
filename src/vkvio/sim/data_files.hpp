// SPDX-License-Identifier: BSD-3-Clause
// The repository's data/ folder (scenes, calibrations, configs, trajectories), so the simulator's
// inputs can be named ("room", "hall") instead of spelled out as paths.
#pragma once

#include <filesystem>
#include <string_view>

namespace vkvio::sim {

/// $VKVIO_DATA_DIR when set, else the data/ folder of the source tree this was built from.
std::filesystem::path data_dir();

/// `name_or_path` itself when it is an existing file, else data_dir()/subfolder/name(.json).
/// Throws vkvio::Error naming both places tried.
std::filesystem::path resolve_data_file(std::string_view name_or_path, std::string_view subfolder);

}  // namespace vkvio::sim
