// SPDX-License-Identifier: BSD-3-Clause
// The viewer's port option of `vkvio run --view [PORT]` and `vkvio view --port PORT`.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

#include "vkvio/core/error.hpp"
#include "vkvio/viewer/live_view.hpp"

namespace vkvio::app {

/// `text` as a TCP port; empty: the default one. 0 asks the system for a free port (the viewer
/// prints which one).
inline uint16_t parse_port(std::string_view option, const std::string& text) {
  if (text.empty()) return viewer::kDefaultViewPort;
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), port);
  if (ec != std::errc() || end != text.data() + text.size() || port > 65535) {
    throw make_error("{} {}: expected a TCP port 0-65535 (0: any free one)", option, text);
  }
  return static_cast<uint16_t>(port);
}

}  // namespace vkvio::app
