// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/frontend_factory.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cpu/cpu_frontend.hpp"

namespace vkvio::frontend {

std::vector<std::string_view> frontend_kinds() { return {"cpu"}; }

std::unique_ptr<Frontend> make_frontend(std::string_view kind, const FrontendConfig& config,
                                        const camera::Calibration& calibration) {
  if (kind == "cpu") return std::make_unique<cpu::CpuFrontend>(config, calibration);
  throw make_error("frontend '{}' is not available (expected one of: {})", kind, fmt::join(frontend_kinds(), ", "));
}

}  // namespace vkvio::frontend
