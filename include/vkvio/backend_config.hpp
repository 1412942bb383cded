// SPDX-License-Identifier: BSD-3-Clause
// Public API: backend::BackendConfig (the sliding-window estimator's settings, Basalt's defaults)
// and load_backend_config, which reads the "config.vio_*" keys of a Basalt config JSON.
#pragma once

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/backend_config_json.hpp"
