// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/core/install_paths.hpp"

#include <system_error>

namespace vkvio {

std::optional<std::filesystem::path> installed_share_dir(const std::filesystem::path& subfolder) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.parent_path().filename() != "bin") return std::nullopt;
  const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "vkvio" / subfolder;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

}  // namespace vkvio
