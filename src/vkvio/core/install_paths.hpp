// SPDX-License-Identifier: BSD-3-Clause
// Where an installed vkvio keeps its data files (cmake/vkvio_install.cmake): <prefix>/share/vkvio,
// found from the running executable (<prefix>/bin/vkvio), so that an installed app does not
// depend on the source tree it was built from.
#pragma once

#include <filesystem>
#include <optional>

namespace vkvio {

/// <prefix>/share/vkvio/`subfolder` when the running executable is <prefix>/bin/NAME and that
/// folder exists; nothing otherwise (a build tree, a Python interpreter elsewhere).
[[nodiscard]] std::optional<std::filesystem::path> installed_share_dir(const std::filesystem::path& subfolder);

}  // namespace vkvio
