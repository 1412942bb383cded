// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/core/version.hpp"

namespace vkvio {

std::string_view version() { return VKVIO_VERSION; }

}  // namespace vkvio
