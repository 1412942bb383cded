// SPDX-License-Identifier: BSD-3-Clause
// The whole public API of VkVIO in one include (docs/integration.md lists what each header holds).
// Only the headers directly under vkvio/ are the API; those in vkvio/<module>/ are installed
// because these include them, and may change without notice.
#pragma once

#include "vkvio/backend_config.hpp"
#include "vkvio/calibration.hpp"
#include "vkvio/dataset.hpp"
#include "vkvio/error.hpp"
#include "vkvio/frontend.hpp"
#include "vkvio/odometry.hpp"
#include "vkvio/trajectory.hpp"
#include "vkvio/types.hpp"
#include "vkvio/version.hpp"
