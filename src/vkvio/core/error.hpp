// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace vkvio {

/// The one exception type thrown at the library's boundaries. Its message names what went wrong,
/// where (file, field, line) and what was expected, on one line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Builds an Error with an fmt-formatted message.
template <typename... Args>
[[nodiscard]] Error make_error(fmt::format_string<Args...> format, Args&&... args) {
  return Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace vkvio

/// Checks a programmer invariant (never user input) and prints the values involved.
#define VKVIO_ENSURE(condition, ...)                                                                         \
  do {                                                                                                       \
    if (!(condition)) {                                                                                      \
      throw ::vkvio::Error(fmt::format("{}:{}: invariant '{}' violated: {}", __FILE__, __LINE__, #condition, \
                                       fmt::format(__VA_ARGS__)));                                           \
    }                                                                                                        \
  } while (false)
