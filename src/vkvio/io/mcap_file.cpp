// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/mcap_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;
using mcap::ByteReader;
using mcap::Op;

namespace {

std::string_view op_name(Op op) {
  switch (op) {
    case Op::Header: return "Header";
    case Op::Footer: return "Footer";
    case Op::Schema: return "Schema";
    case Op::Channel: return "Channel";
    case Op::Message: return "Message";
    case Op::Chunk: return "Chunk";
    case Op::MessageIndex: return "Message Index";
    case Op::ChunkIndex: return "Chunk Index";
    case Op::Attachment: return "Attachment";
    case Op::AttachmentIndex: return "Attachment Index";
    case Op::Statistics: return "Statistics";
    case Op::Metadata: return "Metadata";
    case Op::MetadataIndex: return "Metadata Index";
    case Op::SummaryOffset: return "Summary Offset";
    case Op::DataEnd: return "Data End";
  }
  return "unknown";
}

/// Names go into one-line messages: a control character (a damaged byte) is shown as '?'.
std::string printable(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
  }
  return text;
}

uint64_t load_u64(const uint8_t* p) {
  uint64_t v = 0;
  std::memcpy(&v, p, 8);
  return v;
}

}  // namespace

struct McapFile::ScanContext {
  const std::function<bool(std::size_t)>& wanted;
  const std::function<void(const BagMessage&)>& on_message;
  const std::function<void(uint64_t, uint64_t)>& progress;
  uint64_t done_before = 0;  ///< bytes of the files already scanned
  uint64_t total = 0;
  std::string file_name;
};

McapFile::McapFile(std::vector<fs::path> paths, std::string name) : name_(std::move(name)) {
  for (const fs::path& path : paths) {
    File file;
    file.path = path;
    file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (file.fd < 0) throw make_error("{}: cannot open MCAP file: {}", path.string(), std::strerror(errno));
    files_.push_back(file);  // closed by the destructor from here on, also if the checks below throw
    const off_t size = ::lseek(file.fd, 0, SEEK_END);
    if (size < 0) throw make_error("{}: cannot read the file size: {}", path.string(), std::strerror(errno));
    files_.back().size = static_cast<uint64_t>(size);
    std::array<uint8_t, 8> magic{};
    if (files_.back().size >= magic.size()) read_at(files_.back(), 0, magic.data(), magic.size());
    if (files_.back().size < magic.size() || magic != mcap::kMagic) {
      throw make_error("{}: not an MCAP file (expected it to start with the bytes 0x89 'MCAP0' CR LF)", path.string());
    }
  }
}

McapFile::~McapFile() {
  for (const File& file : files_) ::close(file.fd);
}

void McapFile::read_at(const File& file, uint64_t offset, uint8_t* out, std::size_t count) const {
  std::size_t done = 0;
  while (done < count) {
    const ssize_t n = ::pread(file.fd, out + done, count - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw make_error("{}: cannot read {} bytes at byte {}: {}", file.path.string(), count, offset,
                       n == 0 ? "file ends" : std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

std::vector<uint8_t> McapFile::block_plain_bytes(const Block& block) const {
  const File& file = files_[block.file];
  std::vector<uint8_t> stored(block.stored_bytes);
  read_at(file, block.data_offset, stored.data(), stored.size());
  if (block.compression == mcap::Compression::None) return stored;
  return mcap::decompress(stored, block.compression, block.plain_bytes,
                          fmt::format("{}: chunk at byte {}", file.path.string(), block.record_offset));
}

std::string McapFile::handle_record(Op op, std::span<const uint8_t> content, std::size_t block, uint64_t content_offset,
                                    ScanContext& context) {
  const std::size_t file = blocks_[block].file;
  ByteReader in(content);
  if (op == Op::Schema) {
    const auto id = in.get<uint16_t>();
    std::string schema_name = printable(in.str());
    (void)in.str();                     // encoding: ros2msg or ros2idl; only the type name matters here
    (void)in.take(in.get<uint32_t>());  // the definition
    if (!in.ok()) return "Schema record cut short";
    schema_names_[{file, id}] = std::move(schema_name);
    return {};
  }
  if (op == Op::Channel) {
    const auto id = in.get<uint16_t>();
    const auto schema_id = in.get<uint16_t>();
    std::string topic = printable(in.str());
    std::string encoding = printable(in.str());
    if (!in.ok()) return "Channel record cut short";
    if (topic_of_channel_.count({file, id}) != 0) return {};  // the summary repeats the data section's channels
    std::string type;
    if (schema_id != 0) {
      const auto schema = schema_names_.find({file, schema_id});
      if (schema == schema_names_.end()) {
        return fmt::format("Channel {} ({}) names schema {} that no Schema record before it declared", id, topic,
                           schema_id);
      }
      type = schema->second;
    }
    const auto known = std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& t) { return t.name == topic; });
    topic_of_channel_[{file, id}] = static_cast<std::size_t>(known - topics_.begin());
    channel_encodings_[{file, id}] = encoding;
    if (known == topics_.end()) {
      topics_.push_back({std::move(topic), std::move(type)});
      topic_encodings_.push_back(std::move(encoding));
    }
    return {};
  }
  // Message: channel, sequence, log time, publish time, then the serialized message.
  const auto channel = in.get<uint16_t>();
  (void)in.get<uint32_t>();
  const auto log_time_ns = in.get<uint64_t>();
  (void)in.get<uint64_t>();
  if (!in.ok()) return "Message record cut short";
  const std::size_t data_pos = in.pos();
  const auto topic = topic_of_channel_.find({file, channel});
  if (topic == topic_of_channel_.end()) {
    return fmt::format("Message of channel {} that no Channel record before it declared", channel);
  }
  if (!context.wanted(topic->second)) return {};
  const std::string& encoding = channel_encodings_[{file, channel}];
  if (encoding != "cdr") {
    throw make_error("{}: topic {} has message encoding '{}' (expected cdr: VkVIO decodes ROS 2 CDR messages only)",
                     context.file_name, topics_[topic->second].name, encoding);
  }
  if (log_time_ns > static_cast<uint64_t>(INT64_MAX)) return "Message log_time past the year 2262";
  BagMessage message;
  message.topic = topic->second;
  message.receive_t_ns = static_cast<int64_t>(log_time_ns);
  message.bytes = content.subspan(data_pos);
  if (message.bytes.size() > UINT32_MAX) return "Message of more than 4 GiB";
  message.ref.a = block;
  message.ref.b = content_offset + data_pos;
  message.ref.length = static_cast<uint32_t>(message.bytes.size());
  context.on_message(message);
  return {};
}

std::string McapFile::scan_chunk(std::size_t file_index, uint64_t record_offset, std::span<const uint8_t> content,
                                 uint64_t content_offset, bool cut_off, ScanContext& context) {
  const std::string where = fmt::format("{}: Chunk at byte {}", context.file_name, record_offset);
  ByteReader in(content);
  (void)in.get<uint64_t>();  // message start and end times
  (void)in.get<uint64_t>();
  const auto plain_bytes = in.get<uint64_t>();
  const auto crc = in.get<uint32_t>();
  const std::string compression_name = in.str();
  const auto records_bytes = in.get<uint64_t>();
  if (!in.ok())
    return fmt::format("{}: {}", where, cut_off ? "file ends inside its header (cut off?)" : "header cut short");
  const auto compression = mcap::compression_from_record_name(compression_name);
  if (!compression) {
    return fmt::format("{}: compression '{}' is not known (expected none, zstd or lz4)", where, compression_name);
  }
  const uint64_t available = content.size() - in.pos();
  if (records_bytes > available && !cut_off)
    return fmt::format("{}: records length {} past its end", where, records_bytes);
  if (records_bytes > available && *compression != mcap::Compression::None) {
    return fmt::format("{}: file ends inside this {} chunk (cut off?)", where, compression_name);
  }
  Block block;
  block.file = file_index;
  block.data_offset = content_offset + in.pos();
  block.stored_bytes = std::min(records_bytes, available);
  block.plain_bytes = *compression == mcap::Compression::None ? block.stored_bytes : plain_bytes;
  block.compression = *compression;
  block.record_offset = record_offset;
  const std::span<const uint8_t> stored = in.take(block.stored_bytes);
  std::vector<uint8_t> plain;
  try {
    plain = mcap::decompress(stored, block.compression, block.plain_bytes, where);
  } catch (const Error& e) {
    return e.what();
  }
  const bool partial = block.stored_bytes < records_bytes;
  if (crc != 0 && !partial && mcap::crc32(plain) != crc) {
    return fmt::format("{}: uncompressed_crc does not match the records (corrupt)", where);
  }
  blocks_.push_back(block);
  const std::size_t block_index = blocks_.size() - 1;
  std::size_t pos = 0;
  while (pos < plain.size()) {
    const auto record_where = [&] { return fmt::format("{}, record at chunk offset {}", where, pos); };
    if (plain.size() - pos < mcap::kRecordPrefixBytes) {
      return fmt::format("{}: {}", record_where(), partial ? "file ends inside it (cut off?)" : "record cut short");
    }
    const auto op = static_cast<Op>(plain[pos]);
    const uint64_t length = load_u64(plain.data() + pos + 1);
    if (length > plain.size() - pos - mcap::kRecordPrefixBytes) {
      return fmt::format("{}: {}", record_where(),
                         partial ? "file ends inside it (cut off?)" : "length past the chunk's end");
    }
    if (op != Op::Schema && op != Op::Channel && op != Op::Message) {
      return fmt::format("{}: opcode 0x{:02x} is not allowed inside a chunk (corrupt?)", record_where(),
                         static_cast<unsigned>(op));
    }
    const std::size_t content_pos = pos + mcap::kRecordPrefixBytes;
    const std::string why =
        handle_record(op, std::span<const uint8_t>(plain).subspan(content_pos, static_cast<std::size_t>(length)),
                      block_index, content_pos, context);
    if (!why.empty()) return fmt::format("{}: {}", record_where(), why);
    pos = content_pos + static_cast<std::size_t>(length);
  }
  if (partial) return fmt::format("{}: file ends inside this chunk (cut off?)", where);
  return {};
}

std::string McapFile::scan_file(std::size_t file_index, ScanContext& context) {
  const File& file = files_[file_index];
  context.file_name = file.path.string();
  // Messages outside chunks point into the file itself.
  blocks_.push_back({file_index, 0, file.size, file.size, mcap::Compression::None, 0});
  const std::size_t file_block = blocks_.size() - 1;
  uint64_t pos = mcap::kMagic.size();
  bool first = true;
  std::vector<uint8_t> content;
  while (true) {
    const uint64_t left = file.size - pos;
    if (left == 0) return fmt::format("{}: file ends at byte {} without a Footer (cut off?)", context.file_name, pos);
    if (left < mcap::kRecordPrefixBytes) {
      return fmt::format("{}: file ends inside the record at byte {} (cut off?)", context.file_name, pos);
    }
    uint8_t prefix[mcap::kRecordPrefixBytes];
    read_at(file, pos, prefix, sizeof(prefix));
    const auto op = static_cast<Op>(prefix[0]);
    const uint64_t length = load_u64(prefix + 1);
    const uint64_t content_offset = pos + mcap::kRecordPrefixBytes;
    const bool cut_off = length > file.size - content_offset;
    const auto where = [&] { return fmt::format("{}: {} record at byte {}", context.file_name, op_name(op), pos); };
    if (first && op != Op::Header) return fmt::format("{}: does not start with a Header record (corrupt?)", where());
    first = false;
    if (op == Op::Chunk) {
      const uint64_t have = cut_off ? file.size - content_offset : length;
      content.resize(static_cast<std::size_t>(have));
      read_at(file, content_offset, content.data(), content.size());
      std::string stopped = scan_chunk(file_index, pos, content, content_offset, cut_off, context);
      if (!stopped.empty()) return stopped;
    } else if (cut_off) {
      return fmt::format("{}: file ends inside it (cut off?)", where());
    } else if (op == Op::Schema || op == Op::Channel || op == Op::Message) {
      content.resize(static_cast<std::size_t>(length));
      read_at(file, content_offset, content.data(), content.size());
      const std::string why = handle_record(op, content, file_block, content_offset, context);
      if (!why.empty()) return fmt::format("{}: {}", where(), why);
    } else if (op == Op::DataEnd || op == Op::Footer) {
      // The data section is over; the summary after it repeats channels and indexes what came before.
      return {};
    } else if (static_cast<uint8_t>(op) == 0) {
      return fmt::format("{}: opcode 0x00 is not a record (corrupt?)", where());
    }
    // Anything else (the Header, indexes, attachments, metadata, opcodes of later format
    // versions) carries nothing a VIO run needs: the specification asks readers to skip it.
    pos = content_offset + length;
    context.progress(context.done_before + pos, context.total);
  }
}

BagScanResult McapFile::scan(const std::function<bool(std::size_t)>& wanted,
                             const std::function<void(const BagMessage&)>& on_message,
                             const std::function<void(uint64_t, uint64_t)>& progress) {
  ScanContext context{wanted, on_message, progress, 0, 0, {}};
  for (const File& file : files_) context.total += file.size;
  BagScanResult result;
  for (std::size_t f = 0; f < files_.size(); ++f) {
    std::string stopped = scan_file(f, context);
    if (!stopped.empty()) {
      result.complete = false;
      result.stopped_reason = std::move(stopped);
      return result;
    }
    context.done_before += files_[f].size;
  }
  progress(context.total, context.total);
  return result;
}

std::vector<uint8_t> McapFile::read(const BagMessageRef& ref) const {
  VKVIO_ENSURE(ref.a < blocks_.size(), "block {} of {}", ref.a, blocks_.size());
  const Block& block = blocks_[ref.a];
  std::vector<uint8_t> bytes(ref.length);
  if (block.compression == mcap::Compression::None) {
    read_at(files_[block.file], block.data_offset + ref.b, bytes.data(), bytes.size());
    return bytes;
  }
  const std::lock_guard lock(cache_mutex_);
  if (cached_block_ != ref.a) {
    cached_plain_ = block_plain_bytes(block);
    cached_block_ = ref.a;
  }
  VKVIO_ENSURE(ref.b + ref.length <= cached_plain_.size(), "message at {} + {} in a chunk of {}", ref.b, ref.length,
               cached_plain_.size());
  std::memcpy(bytes.data(), cached_plain_.data() + ref.b, bytes.size());
  return bytes;
}

}  // namespace vkvio::io
