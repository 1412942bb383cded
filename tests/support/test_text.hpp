// SPDX-License-Identifier: BSD-3-Clause
// Text helpers of many tests: the message an error carries, a file's whole text, a substring test.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "vkvio/core/error.hpp"

namespace vkvio::test {

/// The message of the vkvio::Error that `call` throws, or "(no error)" when it throws none (any
/// other exception goes on to the test, which then fails naming it).
inline std::string error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

/// The whole file, byte for byte ('' when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace vkvio::test
