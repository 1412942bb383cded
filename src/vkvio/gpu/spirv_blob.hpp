// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace vkvio::gpu {

/// A SPIR-V module embedded at build time (see cmake/vkvio_shaders.cmake).
struct SpirvBlob {
  std::string_view name;
  std::span<const uint32_t> words;
};

}  // namespace vkvio::gpu
