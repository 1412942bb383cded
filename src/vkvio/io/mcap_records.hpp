// SPDX-License-Identifier: BSD-3-Clause
// The byte-level pieces of the MCAP container format (https://mcap.dev/spec, major version 0),
// shared by the reader and the writer: the magic, the record opcodes, little-endian field
// readers/writers and the CRC-32 the format uses. Written from the published specification.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkvio::io::mcap {

/// 0x89 "MCAP" '0' "\r\n": the first and last 8 bytes of every file.
inline constexpr std::array<uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

/// opcode (1 byte) + content length (8 bytes) before every record's content.
inline constexpr std::size_t kRecordPrefixBytes = 9;

/// CRC-32 (ISO-HDLC, the zlib/PNG one) that MCAP uses for chunks, the data and summary sections;
/// `crc` continues a previous call's result (start with 0).
uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc = 0);

/// Appends little-endian fields to a growing buffer.
class ByteWriter {
 public:
  template <typename T>
  void put(T value) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));  // the platforms VkVIO builds on are little-endian
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
  }
  void raw(std::span<const uint8_t> data) { bytes_.insert(bytes_.end(), data.begin(), data.end()); }
  /// String: uint32 byte count then the bytes.
  void str(std::string_view s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  /// Opens a record: opcode and a length patched by end_record().
  std::size_t begin_record(Op op) {
    put<uint8_t>(static_cast<uint8_t>(op));
    const std::size_t at = bytes_.size();
    put<uint64_t>(0);
    return at;
  }
  void end_record(std::size_t length_at) { patch<uint64_t>(length_at, bytes_.size() - length_at - 8); }
  /// Opens a uint32 byte-length prefix (maps and arrays), patched by end_u32_length().
  std::size_t begin_u32_length() {
    const std::size_t at = bytes_.size();
    put<uint32_t>(0);
    return at;
  }
  void end_u32_length(std::size_t at) { patch<uint32_t>(at, static_cast<uint32_t>(bytes_.size() - at - 4)); }
  template <typename T>
  void patch(std::size_t at, T value) {
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  [[nodiscard]] std::vector<uint8_t>& bytes() { return bytes_; }
  [[nodiscard]] std::size_t size() const { return bytes_.size(); }
  void clear() { bytes_.clear(); }

 private:
  std::vector<uint8_t> bytes_;
};

/// Reads little-endian fields from a record's content; every read is bounds-checked and a failed
/// one leaves the reader failed (ok() false) so that a caller checks once at the end.
class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    T value{};
    if (!ok_ || bytes_.size() - pos_ < sizeof(T)) {
      ok_ = false;
      return value;
    }
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string str() {
    const uint32_t n = get<uint32_t>();
    const std::span<const uint8_t> s = take(n);
    return std::string(reinterpret_cast<const char*>(s.data()), s.size());
  }
  std::span<const uint8_t> take(uint64_t n) {
    if (!ok_ || bytes_.size() - pos_ < n) {
      ok_ = false;
      return {};
    }
    const std::span<const uint8_t> s = bytes_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::span<const uint8_t> rest() { return take(bytes_.size() - pos_); }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t pos() const { return pos_; }

 private:
  std::span<const uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

/// Chunk compression: "" (none), "zstd" or "lz4" (the LZ4 frame format).
enum class Compression { None, Zstd, Lz4 };

/// "none", "zstd" or "lz4" (the command-line spelling); throws vkvio::Error naming the accepted values.
Compression compression_from_name(std::string_view name);
/// The spelling in a Chunk record: "", "zstd", "lz4".
std::string_view compression_record_name(Compression compression);
/// nullopt for a name the format does not define.
std::optional<Compression> compression_from_record_name(std::string_view name);

std::vector<uint8_t> compress(std::span<const uint8_t> plain, Compression compression);
/// Throws vkvio::Error starting with `where` when the bytes do not decompress to `plain_bytes`.
std::vector<uint8_t> decompress(std::span<const uint8_t> stored, Compression compression, uint64_t plain_bytes,
                                const std::string& where);

}  // namespace vkvio::io::mcap
