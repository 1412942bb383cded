// SPDX-License-Identifier: BSD-3-Clause
// The one way to build a frontend: by kind and device, so that the app, the Python module, the
// examples and the benchmarks pick one with a flag and get the same frontend.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"

namespace vkvio::frontend {

/// The names make_frontend accepts in this build ("cpu", plus any GPU frontend compiled in).
std::vector<std::string_view> frontend_kinds();

/// `kind` "cpu" or "vulkan"; `device` picks the Vulkan device by index or part of its name
/// (empty: config.vulkan_device, and when that is empty too, the best one; Frontend::device_name()
/// says which it got). Throws vkvio::Error naming the accepted kinds when `kind` is unknown, for a
/// device given to the CPU frontend, and whatever the frontend's constructor throws (bad config
/// field, unusable calibration, missing GPU feature).
std::unique_ptr<Frontend> make_frontend(std::string_view kind, const FrontendConfig& config,
                                        const camera::Calibration& calibration, const std::string& device = {});

}  // namespace vkvio::frontend
