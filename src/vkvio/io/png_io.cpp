// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/png_io.hpp"

#include <png.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/io/checked_file.hpp"

namespace vkvio::io {
namespace {

// libpng reports errors by calling a callback that must not return; we longjmp back into the
// function that called libpng. The functions holding a setjmp keep only trivially destructible
// locals, so the jump never skips a destructor; buffers live in their callers.
struct PngErrorState {
  char message[256] = {};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message != nullptr ? message : "unknown error");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp /*png*/, png_const_charp /*message*/) {
  // Warnings (unknown chunks, odd iCCP profiles) do not affect the pixels we read.
}

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr open_for_read(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw make_error("{}: image file not found", path.string());
  if (std::filesystem::is_directory(path, ec)) throw make_error("{}: is a folder, expected a PNG file", path.string());
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw make_error("{}: cannot open image file: {}", path.string(), std::strerror(errno));
  png_byte signature[8] = {};
  const std::size_t n = std::fread(signature, 1, sizeof(signature), file.get());
  if (n != sizeof(signature) || png_sig_cmp(signature, 0, sizeof(signature)) != 0) {
    throw make_error("{}: not a PNG file (bad signature)", path.string());
  }
  return file;
}

/// Owns libpng's read (kWrite false) or write structs; the two differ only in create/destroy.
template <bool kWrite>
class PngStructs {
 public:
  PngStructs() {
    if constexpr (kWrite) {
      png_ = png_create_write_struct(PNG_LIBPNG_VER_STRING, &errors_, on_png_error, on_png_warning);
    } else {
      png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, &errors_, on_png_error, on_png_warning);
    }
    if (png_ != nullptr) info_ = png_create_info_struct(png_);
    if (png_ == nullptr || info_ == nullptr) {
      throw make_error("libpng: out of memory creating a {} struct", kWrite ? "write" : "read");
    }
  }
  ~PngStructs() {
    if constexpr (kWrite) {
      png_destroy_write_struct(&png_, &info_);
    } else {
      png_destroy_read_struct(&png_, &info_, nullptr);
    }
  }
  PngStructs(const PngStructs&) = delete;
  PngStructs& operator=(const PngStructs&) = delete;

  png_structp png() const { return png_; }
  png_infop info() const { return info_; }
  const char* message() const { return errors_.message; }

 private:
  PngErrorState errors_;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};
using PngReader = PngStructs<false>;
using PngWriter = PngStructs<true>;

struct DecodedLayout {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int channels = 0;
  int bit_depth = 0;  ///< 8 or 16 after the transformations below
  std::size_t row_bytes = 0;
};

/// Deflate packs at most ~1032:1, so a file of n bytes holds at most ~1032·n bytes of pixels. A
/// corrupt 80-byte header announcing 65536x65536 RGB16 would otherwise have us allocate 24 GiB
/// before libpng finds the data missing. True when the size is unknown (not a plain file).
bool pixels_fit_in_file(std::FILE* file, uint64_t decoded_bytes) {
  struct stat st {};
  const int fd = ::fileno(file);
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return true;
  constexpr uint64_t kMaxDeflateRatio = 1032;
  return decoded_bytes <= (static_cast<uint64_t>(st.st_size) + 1024) * kMaxDeflateRatio;
}

/// Reads the header and sets up expansion so every row comes out as 8- or 16-bit samples
/// (16-bit in host byte order). Returns false on a libpng error.
bool read_header(png_structp png, png_infop info, std::FILE* file, bool header_only, DecodedLayout* layout) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  layout->width = png_get_image_width(png, info);
  layout->height = png_get_image_height(png, info);
  if (header_only) return true;
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((color_type & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  if (bit_depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  layout->channels = png_get_channels(png, info);
  layout->bit_depth = png_get_bit_depth(png, info);
  layout->row_bytes = png_get_rowbytes(png, info);
  if (!pixels_fit_in_file(file, static_cast<uint64_t>(layout->row_bytes) * layout->height)) {
    png_error(png, "the header's image size needs more data than the file holds (corrupt header)");
  }
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

/// Decoded samples of a whole PNG: `channels` interleaved samples of 8 or 16 bits per pixel.
struct DecodedPng {
  DecodedLayout layout;
  std::vector<png_byte> bytes;
};

DecodedPng decode_file(FilePtr file, const std::string& name) {
  PngReader reader;
  DecodedPng decoded;
  if (!read_header(reader.png(), reader.info(), file.get(), false, &decoded.layout)) {
    throw make_error("{}: cannot decode PNG header: {}", name, reader.message());
  }
  const DecodedLayout& layout = decoded.layout;
  if (layout.bit_depth != 8 && layout.bit_depth != 16) {
    throw make_error("{}: unsupported PNG bit depth {} (expected 8 or 16)", name, layout.bit_depth);
  }
  if (layout.width == 0 || layout.height == 0 || layout.width > (1u << 16) || layout.height > (1u << 16)) {
    throw make_error("{}: unsupported PNG size {}x{}", name, layout.width, layout.height);
  }
  decoded.bytes.resize(layout.row_bytes * layout.height);
  std::vector<png_bytep> rows(layout.height);
  for (png_uint_32 y = 0; y < layout.height; ++y) rows[y] = decoded.bytes.data() + y * layout.row_bytes;
  if (!read_rows(reader.png(), reader.info(), rows.data())) {
    throw make_error("{}: cannot decode PNG (corrupt or truncated): {}", name, reader.message());
  }
  return decoded;
}

DecodedPng decode(const std::filesystem::path& path) { return decode_file(open_for_read(path), path.string()); }

bool write_rows(png_structp png, png_infop info, std::FILE* file, png_uint_32 width, png_uint_32 height, int bit_depth,
                int color_type, png_bytepp rows, PngEncoding encoding) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_init_io(png, file);
  if (encoding == PngEncoding::fast) {
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
  }
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

void write_any(const std::filesystem::path& path, int width, int height, int bit_depth, int color_type,
               const uint8_t* pixels, std::size_t row_bytes, PngEncoding encoding = PngEncoding::small) {
  if (width <= 0 || height <= 0)
    throw make_error("{}: cannot write an empty {}x{} image", path.string(), width, height);
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw make_error("{}: cannot open for writing: {}", path.string(), std::strerror(errno));
  PngWriter writer;
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    // libpng's row pointers are non-const but it does not modify rows when writing.
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(pixels + static_cast<std::size_t>(y) * row_bytes);
  }
  errno = 0;
  if (!write_rows(writer.png(), writer.info(), file.get(), static_cast<png_uint_32>(width),
                  static_cast<png_uint_32>(height), bit_depth, color_type, rows.data(), encoding)) {
    // libpng says only "Write Error"; errno still holds why (a full disk, a file-size limit).
    const int error_number = errno;
    throw make_error("{}: cannot write PNG: {}{}", path.string(), writer.message(),
                     error_number != 0 ? ": " + write_error_reason(error_number) : std::string());
  }
  if (std::fflush(file.get()) != 0) {
    throw make_error("{}: cannot write PNG: {}", path.string(), write_error_reason(errno));
  }
  // Closed here, checked: the destructor's fclose would drop a late write error.
  if (std::fclose(file.release()) != 0) {
    throw make_error("{}: cannot write PNG: {}", path.string(), write_error_reason(errno));
  }
}

/// The first channel of every pixel as an Image<T>: 8-bit samples through `from_u8`, 16-bit ones
/// (host order after decode) through `from_u16`.
template <typename T, typename From8, typename From16>
Image<T> first_channel(const DecodedPng& decoded, From8 from_u8, From16 from_u16) {
  const DecodedLayout& layout = decoded.layout;
  Image<T> image(static_cast<int>(layout.width), static_cast<int>(layout.height));
  const auto channels = static_cast<std::size_t>(layout.channels);
  for (png_uint_32 y = 0; y < layout.height; ++y) {
    const png_byte* row = decoded.bytes.data() + y * layout.row_bytes;
    T* out = image.data() + static_cast<std::size_t>(y) * layout.width;
    for (png_uint_32 x = 0; x < layout.width; ++x) {
      if (layout.bit_depth == 8) {
        out[x] = from_u8(row[x * channels]);
      } else {
        uint16_t value = 0;
        std::memcpy(&value, row + 2 * x * channels, 2);
        out[x] = from_u16(value);
      }
    }
  }
  return image;
}

}  // namespace

Image16 read_png_as_u16(const std::filesystem::path& path) {
  return first_channel<uint16_t>(
      decode(path), [](uint8_t v) { return static_cast<uint16_t>(v << 8); }, [](uint16_t v) { return v; });
}

Image8 read_png_u8(const std::filesystem::path& path) {
  return first_channel<uint8_t>(
      decode(path), [](uint8_t v) { return v; }, [](uint16_t v) { return static_cast<uint8_t>(v >> 8); });
}

Image16 decode_png_as_u16(std::span<const uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw make_error("{}: not a PNG (bad signature)", name);
  // fmemopen lets the file-based libpng reader run on bytes already in memory (a bag message).
  FilePtr file(fmemopen(const_cast<uint8_t*>(bytes.data()), bytes.size(), "rb"));
  if (!file) throw make_error("{}: cannot read PNG from memory: {}", name, std::strerror(errno));
  std::fseek(file.get(), 8, SEEK_SET);
  return first_channel<uint16_t>(
      decode_file(std::move(file), name), [](uint8_t v) { return static_cast<uint16_t>(v << 8); },
      [](uint16_t v) { return v; });
}

PngSize read_png_size(const std::filesystem::path& path) {
  FilePtr file = open_for_read(path);
  PngReader reader;
  DecodedLayout layout;
  if (!read_header(reader.png(), reader.info(), file.get(), true, &layout)) {
    throw make_error("{}: cannot decode PNG header: {}", path.string(), reader.message());
  }
  return {static_cast<int>(layout.width), static_cast<int>(layout.height)};
}

void write_png(const std::filesystem::path& path, const Image8& image, PngEncoding encoding) {
  write_any(path, image.width(), image.height(), 8, PNG_COLOR_TYPE_GRAY, image.data(),
            static_cast<std::size_t>(image.width()), encoding);
}

void write_png_u16(const std::filesystem::path& path, const Image16& image) {
  write_any(path, image.width(), image.height(), 16, PNG_COLOR_TYPE_GRAY,
            reinterpret_cast<const uint8_t*>(image.data()), static_cast<std::size_t>(image.width()) * 2);
}

void write_png_rgb(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& rgb) {
  const std::size_t expected =
      static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0)) * 3;
  if (rgb.size() != expected) {
    throw make_error("{}: RGB buffer has {} bytes, expected 3 x {} x {} = {}", path.string(), rgb.size(), width, height,
                     expected);
  }
  write_any(path, width, height, 8, PNG_COLOR_TYPE_RGB, rgb.data(), static_cast<std::size_t>(width) * 3);
}

}  // namespace vkvio::io
