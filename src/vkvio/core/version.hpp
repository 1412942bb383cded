// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string_view>

namespace vkvio {

/// "MAJOR.MINOR.PATCH" of this build.
std::string_view version();

}  // namespace vkvio
