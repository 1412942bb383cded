// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/frontend_factory.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cpu/cpu_frontend.hpp"
#if VKVIO_WITH_VULKAN
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#endif

namespace vkvio::frontend {

std::vector<std::string_view> frontend_kinds() {
#if VKVIO_WITH_VULKAN
  return {"cpu", "vulkan"};
#else
  return {"cpu"};
#endif
}

std::unique_ptr<Frontend> make_frontend(std::string_view kind, const FrontendConfig& config,
                                        const camera::Calibration& calibration, const std::string& device) {
  if (kind == "vulkan") {
#if VKVIO_WITH_VULKAN
    // Validation layers come from VKVIO_VALIDATION.
    gpu::ContextOptions options;
    options.device = device;
    return std::make_unique<vulkan::VulkanFrontend>(config, calibration, options);
#else
    throw Error("--frontend vulkan: this build has no Vulkan frontend (VKVIO_WITH_VULKAN=OFF)");
#endif
  }
  if (kind == "cpu") {
    if (!device.empty()) throw make_error("--device {}: only the vulkan frontend runs on a device", device);
    return std::make_unique<cpu::CpuFrontend>(config, calibration);
  }
  throw make_error("frontend '{}' is not available (expected one of: {})", kind, fmt::join(frontend_kinds(), ", "));
}

}  // namespace vkvio::frontend
