// SPDX-License-Identifier: BSD-3-Clause
// Basalt's config JSON → BackendConfig: the "config.vio_*" keys.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/backend/backend_config.hpp"

namespace vkvio::backend {

/// Reads Basalt's config JSON (top-level "value0" with "config.vio_*" keys, as upstream and the
/// Monado fork write them). Keys it does not set keep their defaults; "config.optical_flow_*",
/// "config.mapper_*" and others are left to their readers. Keys Basalt itself ignores are accepted
/// silently; unknown vio keys and settings VkVIO does not implement (e.g. vio_sqrt_marg = false)
/// are appended to `warnings_out`, one line each, or printed to stderr when it is null. Throws
/// vkvio::Error naming the file and key for unreadable JSON, wrong types or invalid values
/// (BackendConfig::validate()).
BackendConfig load_backend_config(const std::filesystem::path& path, std::vector<std::string>* warnings_out = nullptr);

/// The `lite` preset's backend part (VkVIO paper): 6 keyframes in the window instead of 7.
void apply_lite_preset(BackendConfig& config);

}  // namespace vkvio::backend
