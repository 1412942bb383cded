// SPDX-License-Identifier: BSD-3-Clause
// Locating and running the Python tools of tools/ (plots, the independent ATE check).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace vkvio::eval {

/// The folder holding plot_report.py and eval_check.py: $VKVIO_TOOLS_DIR when set, else the
/// repository's tools/ (a compile definition, so it works from any build folder), which must exist.
/// Throws vkvio::Error saying how to point at it otherwise.
[[nodiscard]] std::filesystem::path tools_dir();

/// $VKVIO_PYTHON when set, else the python3 that CMake found able to import numpy and matplotlib,
/// else "python3" from PATH.
[[nodiscard]] std::string python_interpreter();

/// Runs `python tools_dir()/script args...` with inherited stdout/stderr and returns its exit
/// status (128 + signal when it was killed). Throws vkvio::Error when the script is missing or
/// the interpreter cannot be started.
int run_python_tool(const std::string& script, const std::vector<std::string>& args);

}  // namespace vkvio::eval
