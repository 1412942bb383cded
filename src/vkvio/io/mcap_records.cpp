// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/mcap_records.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>

#include "vkvio/core/error.hpp"

namespace vkvio::io::mcap {
namespace {

/// The reflected CRC-32 table of polynomial 0xEDB88320, built once.
struct Crc32Table {
  std::array<uint32_t, 256> entries{};
  Crc32Table() {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      entries[i] = c;
    }
  }
};

// A chunk larger than this is not plausible for a VIO recording and would only be a way for a
// corrupt size field to ask for all memory.
constexpr uint64_t kMaxPlainChunkBytes = uint64_t{1} << 32;

}  // namespace

uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc) {
  static const Crc32Table table;
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (const uint8_t b : bytes) c = table.entries[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

Compression compression_from_name(std::string_view name) {
  if (name == "none") return Compression::None;
  if (name == "zstd") return Compression::Zstd;
  if (name == "lz4") return Compression::Lz4;
  throw make_error("MCAP compression '{}' is not known (expected none, zstd or lz4)", name);
}

std::string_view compression_record_name(Compression compression) {
  switch (compression) {
    case Compression::Zstd: return "zstd";
    case Compression::Lz4: return "lz4";
    case Compression::None: break;
  }
  return "";
}

std::optional<Compression> compression_from_record_name(std::string_view name) {
  if (name.empty()) return Compression::None;
  if (name == "zstd") return Compression::Zstd;
  if (name == "lz4") return Compression::Lz4;
  return std::nullopt;
}

std::vector<uint8_t> compress(std::span<const uint8_t> plain, Compression compression) {
  if (compression == Compression::None) return {plain.begin(), plain.end()};
  if (compression == Compression::Zstd) {
    std::vector<uint8_t> out(ZSTD_compressBound(plain.size()));
    // Level 3, zstd's default: images compress little better at higher levels and cost far more.
    const std::size_t n = ZSTD_compress(out.data(), out.size(), plain.data(), plain.size(), 3);
    if (ZSTD_isError(n) != 0) throw make_error("zstd compression failed: {}", ZSTD_getErrorName(n));
    out.resize(n);
    return out;
  }
  LZ4F_preferences_t preferences{};
  preferences.frameInfo.contentSize = plain.size();
  std::vector<uint8_t> out(LZ4F_compressFrameBound(plain.size(), &preferences));
  const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), plain.data(), plain.size(), &preferences);
  if (LZ4F_isError(n) != 0) throw make_error("lz4 compression failed: {}", LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<uint8_t> decompress(std::span<const uint8_t> stored, Compression compression, uint64_t plain_bytes,
                                const std::string& where) {
  if (compression == Compression::None) {
    if (stored.size() != plain_bytes) {
      throw make_error("{}: uncompressed chunk holds {} bytes but its header says {}", where, stored.size(),
                       plain_bytes);
    }
    return {stored.begin(), stored.end()};
  }
  if (plain_bytes > kMaxPlainChunkBytes) {
    throw make_error("{}: uncompressed_size {} is not plausible (corrupt?)", where, plain_bytes);
  }
  // The output grows as it is produced rather than being allocated from the header's size, so
  // that a corrupt size field cannot make the reader take gigabytes for a few bytes of input.
  std::vector<uint8_t> plain(static_cast<std::size_t>(std::min<uint64_t>(plain_bytes, 4 * stored.size() + 65536)));
  std::size_t out_pos = 0;
  const auto grow = [&] {
    if (out_pos == plain.size() && plain.size() < plain_bytes) {
      plain.resize(static_cast<std::size_t>(std::min<uint64_t>(plain_bytes, 2 * plain.size())));
    }
  };
  if (compression == Compression::Zstd) {
    ZSTD_DCtx* dctx = ZSTD_createDCtx();
    if (dctx == nullptr) throw make_error("{}: cannot create a zstd decompression context", where);
    ZSTD_inBuffer in{stored.data(), stored.size(), 0};
    std::size_t rc = 0;
    bool progress = true;
    // Until the input is used up and the last frame complete, or no step makes progress (the
    // input ends inside a frame, or the output holds all the header promised and more follows).
    while (progress && (in.pos < in.size || rc != 0)) {
      grow();
      ZSTD_outBuffer out{plain.data(), plain.size(), out_pos};
      const std::size_t in_before = in.pos;
      rc = ZSTD_decompressStream(dctx, &out, &in);
      if (ZSTD_isError(rc) != 0) break;
      progress = in.pos != in_before || out.pos != out_pos;
      out_pos = out.pos;
    }
    ZSTD_freeDCtx(dctx);
    if (ZSTD_isError(rc) != 0 || rc != 0 || out_pos != plain_bytes) {
      throw make_error("{}: zstd chunk does not decompress ({})", where,
                       ZSTD_isError(rc) != 0 ? std::string(ZSTD_getErrorName(rc))
                                             : fmt::format("{} bytes where the header says {}", out_pos, plain_bytes));
    }
    return plain;
  }
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION)) != 0) {
    throw make_error("{}: cannot create an LZ4 decompression context", where);
  }
  std::size_t in_pos = 0;
  std::size_t hint = 1;
  bool progress = true;
  while (progress && hint != 0 && in_pos < stored.size()) {
    grow();
    std::size_t in_bytes = stored.size() - in_pos;
    std::size_t out_bytes = plain.size() - out_pos;
    hint = LZ4F_decompress(dctx, plain.data() + out_pos, &out_bytes, stored.data() + in_pos, &in_bytes, nullptr);
    if (LZ4F_isError(hint) != 0) break;
    progress = in_bytes != 0 || out_bytes != 0;
    in_pos += in_bytes;
    out_pos += out_bytes;
  }
  LZ4F_freeDecompressionContext(dctx);
  if (LZ4F_isError(hint) != 0 || hint != 0 || out_pos != plain_bytes) {
    throw make_error("{}: lz4 chunk does not decompress ({} of {} bytes)", where, out_pos, plain_bytes);
  }
  return plain;
}

}  // namespace vkvio::io::mcap
