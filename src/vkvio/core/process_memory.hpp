// SPDX-License-Identifier: BSD-3-Clause
// The process's resident memory, for long-run checks (memory flat after warm-up).
#pragma once

#include <cstddef>
#include <optional>

namespace vkvio {

/// Resident set size in bytes from /proc/self/statm; nullopt where there is no /proc (not Linux).
[[nodiscard]] std::optional<std::size_t> resident_set_bytes();

}  // namespace vkvio
