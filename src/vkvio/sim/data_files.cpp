// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/data_files.hpp"

#include <cstdlib>

#include "vkvio/core/error.hpp"
#include "vkvio/core/install_paths.hpp"

#ifndef VKVIO_REPO_DATA_DIR
#error "VKVIO_REPO_DATA_DIR must be defined by src/vkvio/sim/module.cmake"
#endif

namespace vkvio::sim {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("VKVIO_DATA_DIR"); env != nullptr && *env != '\0') return env;
  if (const auto installed = installed_share_dir("data")) return *installed;  // an installed app
  return VKVIO_REPO_DATA_DIR;
}

std::filesystem::path resolve_data_file(std::string_view name_or_path, std::string_view subfolder) {
  const std::filesystem::path given(name_or_path);
  if (std::filesystem::is_regular_file(given)) return given;
  const std::filesystem::path dir = data_dir() / subfolder;
  for (const std::filesystem::path& candidate : {dir / given, dir / (std::string(name_or_path) + ".json")}) {
    if (std::filesystem::is_regular_file(candidate)) return candidate;
  }
  throw make_error("'{}': no such file, and no {} or {}.json in {}", name_or_path, name_or_path, name_or_path,
                   dir.string());
}

}  // namespace vkvio::sim
