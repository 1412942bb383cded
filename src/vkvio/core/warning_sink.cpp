// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/core/warning_sink.hpp"

#include <fmt/core.h>

#include <cstdio>

namespace vkvio {

void emit_warning(const WarningSink& sink, const std::string& message) {
  if (sink) {
    sink(message);
  } else {
    fmt::print(stderr, "warning: {}\n", message);
  }
}

}  // namespace vkvio
