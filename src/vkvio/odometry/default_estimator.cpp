// SPDX-License-Identifier: BSD-3-Clause
// The Odometry constructor that wires in VkVIO's own estimator. Separate from odometry.cpp so a
// program (or test) that brings its own estimator does not link the backend.
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {

Odometry::Odometry(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend,
                   const camera::Calibration& calib)
    : Odometry(config, std::move(frontend), [backend_config = config.backend, calib] {
        return backend::make_vio_estimator(backend_config, calib);
      }) {}

}  // namespace vkvio::odometry
