// SPDX-License-Identifier: BSD-3-Clause
// Public API: vkvio::Error, the one exception the library throws at its boundaries, with a
// one-line message naming the file, field or value at fault.
#pragma once

#include "vkvio/core/error.hpp"
