// SPDX-License-Identifier: BSD-3-Clause
// PNG reading and writing through libpng. Reading follows Basalt's conversion rules:
// 8-bit grey is shifted to 16 bits, 8-bit colour keeps its first channel, 16-bit grey is copied.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "vkvio/core/image.hpp"

namespace vkvio::io {

/// Reads a grey or colour PNG as 16-bit grey: 8-bit grey → value << 8, 8-bit RGB/RGBA/grey+alpha →
/// first channel << 8, 16-bit grey copied, 16-bit colour → first channel. Palette PNGs and bit
/// depths below 8 are expanded to 8 bits first. Throws vkvio::Error naming the file when it is
/// missing, not a PNG, truncated or corrupt.
Image16 read_png_as_u16(const std::filesystem::path& path);

/// As read_png_as_u16, from the bytes of a PNG file in memory; errors start with `name`.
Image16 decode_png_as_u16(std::span<const uint8_t> bytes, const std::string& name);

/// Reads a PNG as 8-bit grey: 8-bit grey as is, colour → first channel, 16-bit → high byte.
Image8 read_png_u8(const std::filesystem::path& path);

/// How hard deflate works. `fast` (zlib level 1, Paeth filter on every row) encodes a 752×480
/// rendered frame ~3× faster than `small` (libpng's defaults: level 6, a filter chosen per row)
/// for files ~13 % larger: what a renderer writing thousands of frames wants.
enum class PngEncoding { small, fast };

/// Writes an 8-bit grey PNG. Throws vkvio::Error naming the file when it cannot be written.
void write_png(const std::filesystem::path& path, const Image8& image, PngEncoding encoding = PngEncoding::small);

/// Writes a 16-bit grey PNG (TUM-VI's format; also what tests use to make 16-bit fixtures).
void write_png_u16(const std::filesystem::path& path, const Image16& image);

/// Writes an 8-bit RGB PNG from interleaved `rgb` (3 × width × height bytes, row-major).
void write_png_rgb(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& rgb);

/// Image size [width, height] from the PNG header only, without decoding pixels.
struct PngSize {
  int width = 0;
  int height = 0;
};
PngSize read_png_size(const std::filesystem::path& path);

}  // namespace vkvio::io
