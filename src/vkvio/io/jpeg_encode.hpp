// SPDX-License-Identifier: BSD-3-Clause
// JPEG encoding in memory through libjpeg, for images that are shown rather than measured (the
// MCAP export's and the live viewer's camera image with the tracks drawn).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace vkvio::io {

/// `rgb` holds width × height × 3 bytes, rows top to bottom. `quality` 1..100. Throws vkvio::Error
/// with libjpeg's message on failure.
std::vector<uint8_t> encode_jpeg_rgb(int width, int height, std::span<const uint8_t> rgb, int quality = 80);

}  // namespace vkvio::io
