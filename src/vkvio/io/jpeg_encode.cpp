// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/jpeg_encode.hpp"

#include <csetjmp>
#include <cstdio>  // before jpeglib.h, which uses FILE
#include <cstdlib>
#include <string>

#include <jpeglib.h>

#include "vkvio/core/error.hpp"
#include "vkvio/io/jpeg_errors.hpp"

namespace vkvio::io {
namespace {

/// Only trivially destructible locals live here, so the longjmp skips no destructor.
bool encode(jpeg_compress_struct* jpeg, JpegErrors* errors, int width, int height, const uint8_t* rgb, int quality,
            unsigned char** out, unsigned long* out_bytes) {
  if (setjmp(errors->jump) != 0) return false;
  jpeg_mem_dest(jpeg, out, out_bytes);
  jpeg->image_width = static_cast<JDIMENSION>(width);
  jpeg->image_height = static_cast<JDIMENSION>(height);
  jpeg->input_components = 3;
  jpeg->in_color_space = JCS_RGB;
  jpeg_set_defaults(jpeg);
  jpeg_set_quality(jpeg, quality, TRUE);
  jpeg_start_compress(jpeg, TRUE);
  while (jpeg->next_scanline < jpeg->image_height) {
    auto* row =
        const_cast<JSAMPROW>(rgb + static_cast<std::size_t>(jpeg->next_scanline) * 3 * static_cast<std::size_t>(width));
    jpeg_write_scanlines(jpeg, &row, 1);
  }
  jpeg_finish_compress(jpeg);
  return true;
}

}  // namespace

std::vector<uint8_t> encode_jpeg_rgb(int width, int height, std::span<const uint8_t> rgb, int quality) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    throw make_error("JPEG encoding: {} bytes for a {}x{} RGB image", rgb.size(), width, height);
  }
  jpeg_compress_struct jpeg{};
  JpegErrors errors{};
  jpeg.err = errors.error_manager();
  jpeg_create_compress(&jpeg);
  unsigned char* out = nullptr;
  unsigned long out_bytes = 0;
  const bool ok = encode(&jpeg, &errors, width, height, rgb.data(), quality, &out, &out_bytes);
  jpeg_destroy_compress(&jpeg);
  std::vector<uint8_t> bytes;
  if (ok) bytes.assign(out, out + out_bytes);
  std::free(out);
  if (!ok) throw make_error("JPEG encoding failed: {}", errors.message);
  return bytes;
}

}  // namespace vkvio::io
