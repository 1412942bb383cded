// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/frontend_setup.hpp"

#include <fstream>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cpu/cpu_frontend.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
// Without the Vulkan frontend in this build `--frontend vulkan` says so.
#if VKVIO_WITH_VULKAN && __has_include("vkvio/frontend/vulkan/vulkan_frontend.hpp")
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#define VKVIO_PIPELINE_HAS_VULKAN_FRONTEND 1
#else
#define VKVIO_PIPELINE_HAS_VULKAN_FRONTEND 0
#endif

namespace vkvio::pipeline {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown CPU";
}

std::unique_ptr<frontend::Frontend> make_frontend_on_device(const std::string& kind, const std::string& device,
                                                            const frontend::FrontendConfig& config,
                                                            const camera::Calibration& calib, std::string& device_out) {
  if (kind == "vulkan") {
#if VKVIO_PIPELINE_HAS_VULKAN_FRONTEND
    gpu::ContextOptions options;
    options.device = device;
    auto fe = std::make_unique<frontend::vulkan::VulkanFrontend>(config, calib, options);
    device_out = fe->device_info().name;
    return fe;
#else
    throw Error("--frontend vulkan: this build has no Vulkan frontend (VKVIO_WITH_VULKAN=OFF or not built yet)");
#endif
  }
  if (!device.empty()) throw make_error("--device {}: only the vulkan frontend runs on a device", device);
  device_out = cpu_model();
  return frontend::make_frontend(kind, config, calib);
}

void use_backend_depth_guess(odometry::OdometryConfig& config) {
  config.apply_depth_guess = [](frontend::Frontend& frontend, double depth_m) {
    if (auto* cpu = dynamic_cast<frontend::cpu::CpuFrontend*>(&frontend)) cpu->set_depth_guess_m(depth_m);
#if VKVIO_PIPELINE_HAS_VULKAN_FRONTEND
    if (auto* gpu = dynamic_cast<frontend::vulkan::VulkanFrontend*>(&frontend)) gpu->set_depth_guess_m(depth_m);
#endif
  };
}

}  // namespace vkvio::pipeline
