// SPDX-License-Identifier: BSD-3-Clause
// The host CPU's name, for the device a run reports (the CPU frontend runs on it).
#pragma once

#include <string>

namespace vkvio {

/// The host CPU's model name (/proc/cpuinfo), "unknown CPU" when it says none.
[[nodiscard]] std::string cpu_model();

}  // namespace vkvio
