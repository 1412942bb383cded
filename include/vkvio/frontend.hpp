// SPDX-License-Identifier: BSD-3-Clause
// Public API: the image frontend. frontend::Frontend is the interface both frontends implement
// with the same semantics; make_frontend("cpu" | "vulkan", config, calibration) builds one (the
// Vulkan one owns its device, chosen by FrontendConfig::vulkan_device); FrontendConfig holds
// Basalt's optical-flow settings, load_frontend_config reads them from a Basalt config JSON.
#pragma once

#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
