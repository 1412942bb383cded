// SPDX-License-Identifier: BSD-3-Clause
// Building a frontend by kind on a chosen device, and wiring the backend's depth guess into it:
// what every caller of the pipeline (the vkvio app, the Python package, an embedding program)
// does the same way.
#pragma once

#include <memory>
#include <string>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::pipeline {

/// The host CPU's model name (/proc/cpuinfo), "unknown CPU" when it says none.
[[nodiscard]] std::string cpu_model();

/// `kind` "cpu" or "vulkan" (or any other kind of frontend::make_frontend); `device` picks the
/// Vulkan device by index or name part (empty: the best). `device_out` gets the CPU model or the
/// GPU's name. Throws vkvio::Error for a device given to a CPU frontend or a missing Vulkan build.
[[nodiscard]] std::unique_ptr<frontend::Frontend> make_frontend_on_device(const std::string& kind,
                                                                          const std::string& device,
                                                                          const frontend::FrontendConfig& config,
                                                                          const camera::Calibration& calib,
                                                                          std::string& device_out);

/// Hands the backend's average landmark depth to the CPU or Vulkan frontend before each frame
/// (OdometryConfig::apply_depth_guess: the depth of the cross-camera matching guess and of the
/// non-overlap masks, spec E.1).
void use_backend_depth_guess(odometry::OdometryConfig& config);

}  // namespace vkvio::pipeline
