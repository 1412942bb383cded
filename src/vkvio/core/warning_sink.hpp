// SPDX-License-Identifier: BSD-3-Clause
// Where the library's warnings go: one type and one default for every part that warns (the
// pipeline, the input checks, the bag reader), so that an entry point wires one sink and gets all.
#pragma once

#include <functional>
#include <string>

namespace vkvio {

/// Receives one warning line, without a "warning: " prefix. May be called from any pipeline
/// thread: a sink that keeps state locks it. Empty: the warning goes to stderr.
using WarningSink = std::function<void(const std::string&)>;

/// Hands `message` to `sink`, or prints "warning: <message>" on stderr when the sink is empty.
void emit_warning(const WarningSink& sink, const std::string& message);

}  // namespace vkvio
