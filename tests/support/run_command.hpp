// SPDX-License-Identifier: BSD-3-Clause
// Runs a shell command for a test, capturing its stdout and stderr together with its exit status.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>
#include <utility>

namespace vkvio::test {

/// {exit status (-1 when it did not exit normally or could not start), stdout + stderr}.
inline std::pair<int, std::string> run_capture(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, output};
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace vkvio::test
