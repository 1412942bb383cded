// SPDX-License-Identifier: BSD-3-Clause
// Builds a frontend by name, so the app and benchmarks pick one with a flag.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"

namespace vkvio::frontend {

/// The names make_frontend accepts in this build ("cpu", plus any GPU frontend compiled in).
std::vector<std::string_view> frontend_kinds();

/// Throws vkvio::Error naming the accepted kinds when `kind` is unknown, and whatever the
/// frontend's constructor throws (bad config field, unusable calibration, missing GPU feature).
std::unique_ptr<Frontend> make_frontend(std::string_view kind, const FrontendConfig& config,
                                        const camera::Calibration& calibration);

}  // namespace vkvio::frontend
