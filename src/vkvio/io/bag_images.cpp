// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/bag_images.hpp"

#include <cstdio>
// jpeglib.h needs size_t and FILE declared before it.
#include <jpeglib.h>

#include <csetjmp>
#include <cstring>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/io/jpeg_errors.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::io {
namespace {

enum class Layout { Grey8, Grey16, Rgb, Bgr, Rgba, Bgra, Unknown };

Layout layout_of(const std::string& encoding) {
  if (encoding == "mono8" || encoding == "8UC1") return Layout::Grey8;
  if (encoding == "mono16" || encoding == "16UC1") return Layout::Grey16;
  if (encoding == "rgb8") return Layout::Rgb;
  if (encoding == "bgr8") return Layout::Bgr;
  if (encoding == "rgba8") return Layout::Rgba;
  if (encoding == "bgra8") return Layout::Bgra;
  return Layout::Unknown;
}

uint16_t luma_u16(uint32_t r, uint32_t g, uint32_t b) {
  // OpenCV's RGB2GRAY weights in 14-bit fixed point, rounded.
  const uint32_t y = (r * 4899 + g * 9617 + b * 1868 + (1u << 13)) >> 14;
  return static_cast<uint16_t>(y << 8);
}

/// Decodes into `pixels` (grey, 8 bits); false on a libjpeg error. Only trivially destructible
/// locals live here, so the longjmp skips no destructor.
bool decode_jpeg_grey(jpeg_decompress_struct* jpeg, JpegErrors* errors, std::span<const uint8_t> bytes,
                      std::vector<uint8_t>* pixels, int* width, int* height) {
  if (setjmp(errors->jump) != 0) return false;
  jpeg_mem_src(jpeg, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(jpeg, TRUE);
  // A corrupt header must not make us allocate gigabytes: VkVIO's images are at most 2^16 a side.
  if (jpeg->image_width > (1u << 16) || jpeg->image_height > (1u << 16)) {
    std::snprintf(errors->message, sizeof(errors->message), "image size %ux%u is not plausible", jpeg->image_width,
                  jpeg->image_height);
    return false;
  }
  jpeg->out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(jpeg);
  *width = static_cast<int>(jpeg->output_width);
  *height = static_cast<int>(jpeg->output_height);
  pixels->resize(static_cast<std::size_t>(*width) * static_cast<std::size_t>(*height));
  while (jpeg->output_scanline < jpeg->output_height) {
    JSAMPROW row = pixels->data() + static_cast<std::size_t>(jpeg->output_scanline) * static_cast<std::size_t>(*width);
    jpeg_read_scanlines(jpeg, &row, 1);
  }
  jpeg_finish_decompress(jpeg);
  return true;
}

Image16 decode_jpeg(std::span<const uint8_t> bytes, const std::string& where) {
  jpeg_decompress_struct jpeg{};
  JpegErrors errors;
  jpeg.err = errors.error_manager();
  jpeg_create_decompress(&jpeg);
  std::vector<uint8_t> pixels;
  int width = 0;
  int height = 0;
  const bool ok = decode_jpeg_grey(&jpeg, &errors, bytes, &pixels, &width, &height);
  jpeg_destroy_decompress(&jpeg);
  if (!ok) throw make_error("{}: cannot decode JPEG: {}", where, errors.message);
  Image16 image(width, height);
  for (std::size_t i = 0; i < pixels.size(); ++i) image.data()[i] = static_cast<uint16_t>(pixels[i] << 8);
  return image;
}

}  // namespace

const char* handled_image_encodings() { return "mono8, 8UC1, mono16, 16UC1, rgb8, bgr8, rgba8, bgra8"; }

bool is_handled_image_encoding(const std::string& encoding) { return layout_of(encoding) != Layout::Unknown; }

Image16 decode_raw_image(const RosImageMessage& m, const std::string& where) {
  const Layout layout = layout_of(m.encoding);
  if (layout == Layout::Unknown) {
    throw make_error("{}: image encoding '{}' is not handled (handled: {})", where, m.encoding,
                     handled_image_encodings());
  }
  const std::size_t bytes_per_pixel = layout == Layout::Grey8                            ? 1
                                      : layout == Layout::Grey16                         ? 2
                                      : (layout == Layout::Rgb || layout == Layout::Bgr) ? 3
                                                                                         : 4;
  if (m.width == 0 || m.height == 0 || m.width > (1u << 16) || m.height > (1u << 16)) {
    throw make_error("{}: image size {}x{} is not plausible", where, m.width, m.height);
  }
  if (m.step_bytes < m.width * bytes_per_pixel) {
    throw make_error("{}: step {} is less than width {} x {} bytes per pixel", where, m.step_bytes, m.width,
                     bytes_per_pixel);
  }
  Image16 image(static_cast<int>(m.width), static_cast<int>(m.height));
  for (uint32_t y = 0; y < m.height; ++y) {
    const uint8_t* row = m.data.data() + static_cast<std::size_t>(y) * m.step_bytes;
    uint16_t* out = image.data() + static_cast<std::size_t>(y) * m.width;
    for (uint32_t x = 0; x < m.width; ++x) {
      const uint8_t* p = row + x * bytes_per_pixel;
      switch (layout) {
        case Layout::Grey8: out[x] = static_cast<uint16_t>(p[0] << 8); break;
        case Layout::Grey16:
          out[x] =
              m.is_bigendian ? static_cast<uint16_t>((p[0] << 8) | p[1]) : static_cast<uint16_t>(p[0] | (p[1] << 8));
          break;
        case Layout::Rgb:
        case Layout::Rgba: out[x] = luma_u16(p[0], p[1], p[2]); break;
        case Layout::Bgr:
        case Layout::Bgra: out[x] = luma_u16(p[2], p[1], p[0]); break;
        case Layout::Unknown: break;
      }
    }
  }
  return image;
}

Image16 decode_compressed_image(const RosCompressedImageMessage& m, const std::string& where) {
  static constexpr uint8_t kPngSignature[4] = {0x89, 'P', 'N', 'G'};
  if (m.data.size() >= 8 && std::memcmp(m.data.data(), kPngSignature, 4) == 0) return decode_png_as_u16(m.data, where);
  if (m.data.size() >= 3 && m.data[0] == 0xFF && m.data[1] == 0xD8 && m.data[2] == 0xFF)
    return decode_jpeg(m.data, where);
  throw make_error("{}: compressed image format '{}' is not handled (its data is neither PNG nor JPEG)", where,
                   m.format);
}

}  // namespace vkvio::io
