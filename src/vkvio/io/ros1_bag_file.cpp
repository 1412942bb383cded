// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/ros1_bag_file.hpp"

#include <bzlib.h>
#include <fcntl.h>
#include <lz4frame.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <string_view>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
// Record ops of format 2.0.
constexpr uint8_t kOpMessageData = 0x02;
constexpr uint8_t kOpBagHeader = 0x03;
constexpr uint8_t kOpIndexData = 0x04;
constexpr uint8_t kOpChunk = 0x05;
constexpr uint8_t kOpChunkInfo = 0x06;
constexpr uint8_t kOpConnection = 0x07;
// No real header is this long; a larger length means the bytes are not a record.
constexpr uint32_t kMaxHeaderBytes = 1u << 20;

uint32_t load_u32(const uint8_t* p) {
  uint32_t v = 0;
  std::memcpy(&v, p, 4);
  return v;
}

/// The "name=value" fields of a record header.
class RecordHeader {
 public:
  /// nullopt when the bytes are not a well-formed field list.
  static std::optional<RecordHeader> parse(std::span<const uint8_t> bytes) {
    RecordHeader header;
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      if (bytes.size() - pos < 4) return std::nullopt;
      const uint32_t length = load_u32(bytes.data() + pos);
      pos += 4;
      if (length > bytes.size() - pos) return std::nullopt;
      const std::string_view field(reinterpret_cast<const char*>(bytes.data() + pos), length);
      const std::size_t eq = field.find('=');
      if (eq == std::string_view::npos) return std::nullopt;
      header.fields_.emplace_back(field.substr(0, eq), bytes.subspan(pos + eq + 1, length - eq - 1));
      pos += length;
    }
    return header;
  }

  [[nodiscard]] std::optional<std::span<const uint8_t>> get(std::string_view name) const {
    for (const auto& [key, value] : fields_) {
      if (key == name) return value;
    }
    return std::nullopt;
  }
  [[nodiscard]] std::optional<uint8_t> op() const {
    const auto v = get("op");
    if (!v || v->size() != 1) return std::nullopt;
    return (*v)[0];
  }
  [[nodiscard]] std::optional<uint32_t> u32(std::string_view name) const {
    const auto v = get(name);
    if (!v || v->size() != 4) return std::nullopt;
    return load_u32(v->data());
  }
  [[nodiscard]] std::optional<std::string> str(std::string_view name) const {
    const auto v = get(name);
    if (!v) return std::nullopt;
    return std::string(reinterpret_cast<const char*>(v->data()), v->size());
  }
  /// ROS time: uint32 sec then uint32 nsec.
  [[nodiscard]] std::optional<int64_t> time_ns(std::string_view name) const {
    const auto v = get(name);
    if (!v || v->size() != 8) return std::nullopt;
    return static_cast<int64_t>(load_u32(v->data())) * 1'000'000'000 + load_u32(v->data() + 4);
  }

 private:
  std::vector<std::pair<std::string_view, std::span<const uint8_t>>> fields_;
};

/// One record inside a byte range: header span, data span, and the offset after it.
struct RecordView {
  std::span<const uint8_t> header;
  std::span<const uint8_t> data;
  std::size_t end = 0;
};

/// nullopt with `why` set when the record at `pos` does not fit in `bytes`.
std::optional<RecordView> record_at(std::span<const uint8_t> bytes, std::size_t pos, std::string* why) {
  if (bytes.size() - pos < 4) {
    *why = "record header length cut off";
    return std::nullopt;
  }
  const uint32_t header_bytes = load_u32(bytes.data() + pos);
  if (header_bytes > kMaxHeaderBytes) {
    *why = fmt::format("record header length {} is not plausible", header_bytes);
    return std::nullopt;
  }
  if (bytes.size() - pos - 4 < static_cast<std::size_t>(header_bytes) + 4) {
    *why = "record header cut off";
    return std::nullopt;
  }
  const uint32_t data_bytes = load_u32(bytes.data() + pos + 4 + header_bytes);
  const std::size_t data_pos = pos + 8 + header_bytes;
  if (bytes.size() - data_pos < data_bytes) {
    *why = fmt::format("record data of {} bytes cut off", data_bytes);
    return std::nullopt;
  }
  return RecordView{bytes.subspan(pos + 4, header_bytes), bytes.subspan(data_pos, data_bytes), data_pos + data_bytes};
}

}  // namespace

Ros1BagFile::Ros1BagFile(const fs::path& path) : path_(path), name_(path.string()) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw make_error("{}: cannot open bag: {}", name_, std::strerror(errno));
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  if (size < 0) {
    ::close(fd_);
    throw make_error("{}: cannot read bag size: {}", name_, std::strerror(errno));
  }
  file_size_ = static_cast<uint64_t>(size);
  char magic[kMagic.size()] = {};
  const bool short_file = file_size_ < kMagic.size();
  if (!short_file) read_at(0, reinterpret_cast<uint8_t*>(magic), kMagic.size());
  if (short_file || std::string_view(magic, kMagic.size()) != kMagic) {
    ::close(fd_);
    throw make_error("{}: not a ROS 1 bag of format 2.0 (expected it to start with '#ROSBAG V2.0')", name_);
  }
}

Ros1BagFile::~Ros1BagFile() {
  if (fd_ >= 0) ::close(fd_);
}

void Ros1BagFile::read_at(uint64_t offset, uint8_t* out, std::size_t count) const {
  std::size_t done = 0;
  while (done < count) {
    const ssize_t n = ::pread(fd_, out + done, count - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw make_error("{}: cannot read {} bytes at byte {}: {}", name_, count, offset,
                       n == 0 ? "file ends" : std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

void Ros1BagFile::add_connection(uint32_t conn, const std::string& topic, const std::string& type) {
  if (topic_of_connection_.count(conn) != 0) return;
  // Several connections (e.g. two recorder sessions) may publish one topic: one BagTopic for all.
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name == topic) {
      topic_of_connection_[conn] = i;
      return;
    }
  }
  topic_of_connection_[conn] = topics_.size();
  topics_.push_back({topic, type});
}

std::vector<uint8_t> Ros1BagFile::chunk_plain_bytes(const Chunk& chunk, uint64_t chunk_record_offset) const {
  std::vector<uint8_t> stored(chunk.stored_bytes);
  read_at(chunk.data_offset, stored.data(), stored.size());
  if (chunk.compression == Compression::None) return stored;
  // The output grows with what the stream really gives, up to the size the chunk header declares:
  // allocated up front, a corrupt header's 4 GiB was taken (and zeroed) before the first byte
  // failed to decompress (libFuzzer's out-of-memory finding on ros1_bag).
  const std::size_t declared = chunk.plain_bytes;
  std::vector<uint8_t> plain(std::min<std::size_t>(declared, std::max<std::size_t>(4 * stored.size(), 1 << 16)));
  const auto grow = [&] { plain.resize(std::min<std::size_t>(declared, 2 * plain.size())); };
  std::size_t out_pos = 0;
  if (chunk.compression == Compression::Bz2) {
    bz_stream stream{};
    int rc = BZ2_bzDecompressInit(&stream, 0, 0);
    if (rc != BZ_OK) throw make_error("{}: cannot start bz2 decompression (bzlib error {})", name_, rc);
    stream.next_in = reinterpret_cast<char*>(stored.data());
    stream.avail_in = static_cast<unsigned int>(stored.size());
    while (true) {
      stream.next_out = reinterpret_cast<char*>(plain.data() + out_pos);
      stream.avail_out = static_cast<unsigned int>(plain.size() - out_pos);
      rc = BZ2_bzDecompress(&stream);
      out_pos = plain.size() - stream.avail_out;
      if (rc != BZ_OK) break;  // the end (BZ_STREAM_END) or an error
      // Named as BZ2_bzBuffToBuffDecompress() would: room left, so the input ended before the
      // stream did; or full at the declared size while the stream goes on.
      if (out_pos < plain.size()) rc = BZ_UNEXPECTED_EOF;
      if (out_pos == declared) rc = BZ_OUTBUFF_FULL;
      if (rc != BZ_OK) break;
      grow();
    }
    BZ2_bzDecompressEnd(&stream);
    if (rc != BZ_STREAM_END || out_pos != declared) {
      throw make_error("{}: bz2 chunk at byte {} does not decompress (bzlib error {}, {} of {} bytes)", name_,
                       chunk_record_offset, rc == BZ_STREAM_END ? BZ_OK : rc, out_pos, declared);
    }
    return plain;
  }
  // roslz4 writes the LZ4 frame format.
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) {
    throw make_error("{}: cannot create an LZ4 decompression context", name_);
  }
  std::size_t in_pos = 0;
  std::size_t hint = 1;
  while (hint != 0 && in_pos < stored.size()) {
    if (out_pos == plain.size()) {
      if (plain.size() == declared) break;
      grow();
    }
    std::size_t in_bytes = stored.size() - in_pos;
    std::size_t out_bytes = plain.size() - out_pos;
    hint = LZ4F_decompress(dctx, plain.data() + out_pos, &out_bytes, stored.data() + in_pos, &in_bytes, nullptr);
    if (LZ4F_isError(hint)) break;
    in_pos += in_bytes;
    out_pos += out_bytes;
  }
  LZ4F_freeDecompressionContext(dctx);
  if (LZ4F_isError(hint) || out_pos != declared) {
    throw make_error("{}: lz4 chunk at byte {} does not decompress ({} of {} bytes)", name_, chunk_record_offset,
                     out_pos, declared);
  }
  return plain;
}

std::string Ros1BagFile::scan_chunk(std::size_t chunk_index, uint64_t chunk_record_offset,
                                    std::span<const uint8_t> plain, bool cut_off,
                                    const std::function<bool(std::size_t)>& wanted,
                                    const std::function<void(const BagMessage&)>& on_message) {
  std::size_t pos = 0;
  while (pos < plain.size()) {
    std::string why;
    const auto record = record_at(plain, pos, &why);
    const auto where = [&] {
      return fmt::format("{}: chunk at byte {}, record at chunk offset {}", name_, chunk_record_offset, pos);
    };
    if (!record) return fmt::format("{}: {}", where(), cut_off ? "file ends inside it" : why);
    const auto header = RecordHeader::parse(record->header);
    if (!header || !header->op()) return fmt::format("{}: corrupt record header", where());
    const uint8_t op = *header->op();
    if (op == kOpConnection) {
      const auto conn = header->u32("conn");
      const auto topic = header->str("topic");
      const auto fields = RecordHeader::parse(record->data);
      const auto type = fields ? fields->str("type") : std::nullopt;
      if (!conn || !topic || !type) return fmt::format("{}: connection record lacks conn, topic or type", where());
      add_connection(*conn, *topic, *type);
    } else if (op == kOpMessageData) {
      const auto conn = header->u32("conn");
      const auto time = header->time_ns("time");
      if (!conn || !time) return fmt::format("{}: message record lacks conn or time", where());
      const auto topic = topic_of_connection_.find(*conn);
      if (topic == topic_of_connection_.end()) {
        return fmt::format("{}: message of connection {} that no connection record announced", where(), *conn);
      }
      if (wanted(topic->second)) {
        BagMessage message;
        message.topic = topic->second;
        message.receive_t_ns = *time;
        message.ref.a = chunk_index;
        message.ref.b = static_cast<uint64_t>(record->data.data() - plain.data());
        message.ref.length = static_cast<uint32_t>(record->data.size());
        message.bytes = record->data;
        on_message(message);
      }
    } else {
      return fmt::format("{}: unexpected record op 0x{:02x} inside a chunk", where(), op);
    }
    pos = record->end;
  }
  return {};
}

BagScanResult Ros1BagFile::scan(const std::function<bool(std::size_t)>& wanted,
                                const std::function<void(const BagMessage&)>& on_message,
                                const std::function<void(uint64_t, uint64_t)>& progress) {
  BagScanResult result;
  const auto stop = [&](std::string reason) {
    result.complete = false;
    result.stopped_reason = std::move(reason);
    return result;
  };
  uint64_t pos = kMagic.size();
  std::vector<uint8_t> head;
  while (pos < file_size_) {
    const uint64_t left = file_size_ - pos;
    // A record's lengths and header first; the data (a chunk) is read separately.
    uint8_t length_bytes[4];
    if (left < 8) return stop(fmt::format("{}: file ends inside the record at byte {} (cut off?)", name_, pos));
    read_at(pos, length_bytes, 4);
    const uint32_t header_bytes = load_u32(length_bytes);
    if (header_bytes > kMaxHeaderBytes || header_bytes + 8ull > left) {
      return stop(fmt::format("{}: record at byte {} has {} (file ends or corrupt)", name_, pos,
                              header_bytes > kMaxHeaderBytes ? "an implausible header length" : "its header cut off"));
    }
    head.resize(header_bytes + 4ull);
    read_at(pos + 4, head.data(), head.size());
    const uint32_t data_bytes = load_u32(head.data() + header_bytes);
    const uint64_t data_offset = pos + 8 + header_bytes;
    const auto header = RecordHeader::parse(std::span<const uint8_t>(head.data(), header_bytes));
    if (!header || !header->op()) return stop(fmt::format("{}: corrupt record header at byte {}", name_, pos));
    const uint8_t op = *header->op();
    const bool data_cut_off = data_bytes > file_size_ - data_offset;
    if (op == kOpChunk) {
      const auto compression = header->str("compression");
      const auto plain_size = header->u32("size");
      if (!compression || !plain_size) {
        return stop(fmt::format("{}: chunk at byte {} lacks its compression or size field", name_, pos));
      }
      Chunk chunk;
      chunk.data_offset = data_offset;
      chunk.stored_bytes = data_cut_off ? file_size_ - data_offset : data_bytes;
      chunk.plain_bytes = *plain_size;
      if (*compression == "none") {
        chunk.compression = Compression::None;
        chunk.plain_bytes = chunk.stored_bytes;
      } else if (*compression == "bz2") {
        chunk.compression = Compression::Bz2;
      } else if (*compression == "lz4") {
        chunk.compression = Compression::Lz4;
      } else {
        return stop(fmt::format("{}: chunk at byte {} has compression '{}' (expected none, bz2 or lz4)", name_, pos,
                                *compression));
      }
      if (data_cut_off && chunk.compression != Compression::None) {
        return stop(fmt::format("{}: file ends inside the {} chunk at byte {} (cut off?)", name_, *compression, pos));
      }
      chunks_.push_back(chunk);
      chunk_record_offsets_.push_back(pos);
      std::vector<uint8_t> plain;
      try {
        plain = chunk_plain_bytes(chunk, pos);
      } catch (const Error& e) {
        chunks_.pop_back();
        chunk_record_offsets_.pop_back();
        return stop(e.what());
      }
      std::string stopped = scan_chunk(chunks_.size() - 1, pos, plain, data_cut_off, wanted, on_message);
      if (!stopped.empty()) return stop(std::move(stopped));
      if (data_cut_off) return stop(fmt::format("{}: file ends inside the chunk at byte {} (cut off?)", name_, pos));
    } else if (op == kOpConnection) {
      // The index section repeats each connection; chunks announced them already.
      if (data_cut_off) return stop(fmt::format("{}: file ends inside the record at byte {} (cut off?)", name_, pos));
      std::vector<uint8_t> data(data_bytes);
      read_at(data_offset, data.data(), data.size());
      const auto fields = RecordHeader::parse(data);
      const auto conn = header->u32("conn");
      const auto topic = header->str("topic");
      const auto type = fields ? fields->str("type") : std::nullopt;
      if (!conn || !topic || !type) {
        return stop(fmt::format("{}: connection record at byte {} lacks conn, topic or type", name_, pos));
      }
      add_connection(*conn, *topic, *type);
    } else if (op == kOpBagHeader || op == kOpIndexData || op == kOpChunkInfo) {
      if (data_cut_off) return stop(fmt::format("{}: file ends inside the record at byte {} (cut off?)", name_, pos));
    } else {
      return stop(fmt::format("{}: unknown record op 0x{:02x} at byte {} (corrupt?)", name_, op, pos));
    }
    pos = data_offset + data_bytes;
    progress(pos, file_size_);
  }
  return result;
}

std::vector<uint8_t> Ros1BagFile::read(const BagMessageRef& ref) const {
  VKVIO_ENSURE(ref.a < chunks_.size(), "chunk {} of {}", ref.a, chunks_.size());
  const Chunk& chunk = chunks_[ref.a];
  std::vector<uint8_t> bytes(ref.length);
  if (chunk.compression == Compression::None) {
    read_at(chunk.data_offset + ref.b, bytes.data(), bytes.size());
    return bytes;
  }
  const std::lock_guard lock(cache_mutex_);
  if (cached_chunk_ != ref.a) {
    cached_plain_ = chunk_plain_bytes(chunk, chunk_record_offsets_[ref.a]);
    cached_chunk_ = ref.a;
  }
  VKVIO_ENSURE(ref.b + ref.length <= cached_plain_.size(), "message at {} + {} in a chunk of {}", ref.b, ref.length,
               cached_plain_.size());
  std::memcpy(bytes.data(), cached_plain_.data() + ref.b, bytes.size());
  return bytes;
}

}  // namespace vkvio::io
