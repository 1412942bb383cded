// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/environment_remedy.hpp"

#include <fmt/format.h>

namespace vkvio::frontend::vulkan {

void rethrow_start_fault(const Error& error) {
  const std::string message = fmt::format("Vulkan frontend: {} ({})", error.what(), kCpuFrontendRemedy);
  if (const auto* vulkan = dynamic_cast<const gpu::VulkanError*>(&error))
    throw gpu::VulkanError(message, vulkan->result());
  throw Error(message);
}

void rethrow_frame_fault(const gpu::VulkanError& error, std::size_t frame_index, int64_t t_ns) {
  throw gpu::VulkanError(
      fmt::format("Vulkan frontend, frame {} (t_ns {}): {} ({})", frame_index, t_ns, error.what(), kCpuFrontendRemedy),
      error.result());
}

}  // namespace vkvio::frontend::vulkan
