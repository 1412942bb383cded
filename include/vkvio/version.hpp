// SPDX-License-Identifier: BSD-3-Clause
// Public API: vkvio::version(), "MAJOR.MINOR.PATCH" of the library linked in.
#pragma once

#include "vkvio/core/version.hpp"
