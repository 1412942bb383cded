// SPDX-License-Identifier: BSD-3-Clause
// The Odometry constructor that wires in VkVIO's own estimator, and make_odometry(). Separate from
// odometry.cpp so a program (or test) that brings its own estimator does not link the backend.
#include "vkvio/odometry/odometry.hpp"

#include "vkvio/frontend/frontend_factory.hpp"

namespace vkvio::odometry {

Odometry::Odometry(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend,
                   const camera::Calibration& calib)
    : Odometry(config, std::move(frontend), [backend_config = config.backend, calib] {
        return backend::make_vio_estimator(backend_config, calib);
      }) {}

std::unique_ptr<Odometry> make_odometry(const OdometryConfig& config, const frontend::FrontendConfig& frontend_config,
                                        const camera::Calibration& calib, std::string_view frontend_kind,
                                        const std::string& device) {
  return std::make_unique<Odometry>(config, frontend::make_frontend(frontend_kind, frontend_config, calib, device),
                                    calib);
}

}  // namespace vkvio::odometry
