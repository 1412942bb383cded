// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan frontend's environment faults (no driver, no such device, a missing feature or limit,
// a lost device, GPU memory exhausted), rethrown with where they happened and the user's way out:
// the CPU frontend, which needs no GPU.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vkvio/core/error.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::frontend::vulkan {

/// "(the CPU frontend needs no GPU: --frontend cpu)"
inline constexpr const char* kCpuFrontendRemedy = "the CPU frontend needs no GPU: --frontend cpu";

/// A fault while starting the frontend: "Vulkan frontend: <what> (<remedy>)", a VulkanError again
/// when it was one (the VkResult kept).
[[noreturn]] void rethrow_start_fault(const Error& error);

/// A fault during a frame (a lost device, GPU memory exhausted): "Vulkan frontend, frame N (t_ns T):
/// <what> (<remedy>)", the VkResult kept. The pipeline then ends with this error.
[[noreturn]] void rethrow_frame_fault(const gpu::VulkanError& error, std::size_t frame_index, int64_t t_ns);

}  // namespace vkvio::frontend::vulkan
