// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/mcap_writer.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "vkvio/core/error.hpp"
#include "vkvio/core/version.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;
using mcap::ByteWriter;
using mcap::Op;

McapWriter::McapWriter(fs::path path, McapWriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  temporary_ = path_.parent_path() / fmt::format(".{}.{}.tmp", path_.filename().string(), ::getpid());
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (file_ == nullptr) {
    throw make_error("{}: cannot create {}: {}", path_.string(), temporary_.string(), std::strerror(errno));
  }
  append(mcap::kMagic);
  ByteWriter header;
  const std::size_t at = header.begin_record(Op::Header);
  header.str(options_.profile);
  header.str(fmt::format("vkvio {}", version()));
  header.end_record(at);
  append(header.bytes());
}

McapWriter::~McapWriter() {
  if (file_ != nullptr) std::fclose(file_);
  if (!finished_) {
    std::error_code ec;
    fs::remove(temporary_, ec);
  }
}

void McapWriter::append(std::span<const uint8_t> bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw make_error("{}: cannot write {}: {}", path_.string(), temporary_.string(), std::strerror(errno));
  }
  data_crc_ = mcap::crc32(bytes, data_crc_);
  offset_ += bytes.size();
}

uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  VKVIO_ENSURE(next_schema_ != 0, "more than 65535 schemas in {}", path_.string());
  const uint16_t id = next_schema_++;
  ByteWriter record;
  const std::size_t at = record.begin_record(Op::Schema);
  record.put<uint16_t>(id);
  record.str(name);
  record.str(encoding);
  record.str(data);  // uint32 length then the bytes, as a string is
  record.end_record(at);
  schemas_.raw(record.bytes());
  append(record.bytes());
  return id;
}

uint16_t McapWriter::add_channel(std::string_view topic, std::string_view message_encoding, uint16_t schema_id) {
  VKVIO_ENSURE(schema_id < next_schema_, "schema {} not added", schema_id);
  const uint16_t id = next_channel_++;
  VKVIO_ENSURE(next_channel_ != 0, "more than 65535 channels in {}", path_.string());
  ByteWriter record;
  const std::size_t at = record.begin_record(Op::Channel);
  record.put<uint16_t>(id);
  record.put<uint16_t>(schema_id);
  record.str(topic);
  record.str(message_encoding);
  const std::size_t metadata_at = record.begin_u32_length();  // no metadata
  record.end_u32_length(metadata_at);
  record.end_record(at);
  channels_.raw(record.bytes());
  // Outside any chunk, before the messages that use it: a linear reader knows it when they come.
  append(record.bytes());
  return id;
}

void McapWriter::write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                       std::span<const uint8_t> data) {
  VKVIO_ENSURE(channel_id < next_channel_, "channel {} not added", channel_id);
  const uint64_t offset_in_chunk = chunk_.size();
  const std::size_t at = chunk_.begin_record(Op::Message);
  chunk_.put<uint16_t>(channel_id);
  chunk_.put<uint32_t>(static_cast<uint32_t>(channel_message_counts_[channel_id]));  // sequence
  chunk_.put<uint64_t>(log_time_ns);
  chunk_.put<uint64_t>(publish_time_ns);
  chunk_.raw(data);
  chunk_.end_record(at);
  chunk_index_[channel_id].emplace_back(log_time_ns, offset_in_chunk);
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++channel_message_counts_[channel_id];
  ++message_count_;
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.size() == 0) return;
  const std::vector<uint8_t> stored = mcap::compress(chunk_.bytes(), options_.compression);
  ChunkIndexEntry entry;
  entry.start_ns = chunk_start_ns_;
  entry.end_ns = chunk_end_ns_;
  entry.record_offset = offset_;
  entry.compressed_bytes = stored.size();
  entry.plain_bytes = chunk_.size();
  ByteWriter record;
  const std::size_t at = record.begin_record(Op::Chunk);
  record.put<uint64_t>(chunk_start_ns_);
  record.put<uint64_t>(chunk_end_ns_);
  record.put<uint64_t>(chunk_.size());
  record.put<uint32_t>(mcap::crc32(chunk_.bytes()));
  record.str(mcap::compression_record_name(options_.compression));
  record.put<uint64_t>(stored.size());
  // The header is small; the stored records are appended without another copy.
  const std::size_t header_bytes = record.size();
  record.patch<uint64_t>(at, header_bytes - at - 8 + stored.size());
  append(record.bytes());
  append(stored);
  entry.record_bytes = header_bytes + stored.size();

  const uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    ByteWriter index;
    const std::size_t index_at = index.begin_record(Op::MessageIndex);
    index.put<uint16_t>(channel);
    const std::size_t array_at = index.begin_u32_length();
    for (const auto& [t_ns, offset] : entries) {
      index.put<uint64_t>(t_ns);
      index.put<uint64_t>(offset);
    }
    index.end_u32_length(array_at);
    index.end_record(index_at);
    entry.message_index_offsets[channel] = offset_;
    append(index.bytes());
  }
  entry.message_index_bytes = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(entry));
  chunk_.clear();
  chunk_index_.clear();
  chunk_start_ns_ = UINT64_MAX;
  chunk_end_ns_ = 0;
}

void McapWriter::finish() {
  VKVIO_ENSURE(!finished_, "{} finished twice", path_.string());
  flush_chunk();
  ByteWriter data_end;
  const std::size_t data_end_at = data_end.begin_record(Op::DataEnd);
  data_end.put<uint32_t>(data_crc_);
  data_end.end_record(data_end_at);
  append(data_end.bytes());

  // The summary: each group's records, remembered for the Summary Offset records.
  const uint64_t summary_start = offset_;
  data_crc_ = 0;  // from here on the running CRC is the summary's
  struct Group {
    Op op;
    uint64_t start;
    uint64_t bytes;
  };
  std::vector<Group> groups;
  const auto group = [&](Op op, std::span<const uint8_t> bytes) {
    if (bytes.empty()) return;
    groups.push_back({op, offset_, bytes.size()});
    append(bytes);
  };
  group(Op::Schema, schemas_.bytes());
  group(Op::Channel, channels_.bytes());
  ByteWriter statistics;
  const std::size_t statistics_at = statistics.begin_record(Op::Statistics);
  statistics.put<uint64_t>(message_count_);
  statistics.put<uint16_t>(static_cast<uint16_t>(next_schema_ - 1));
  statistics.put<uint32_t>(next_channel_);
  statistics.put<uint32_t>(0);  // attachments
  statistics.put<uint32_t>(0);  // metadata
  statistics.put<uint32_t>(static_cast<uint32_t>(chunk_indexes_.size()));
  statistics.put<uint64_t>(message_count_ == 0 ? 0 : start_ns_);
  statistics.put<uint64_t>(end_ns_);
  const std::size_t counts_at = statistics.begin_u32_length();
  for (const auto& [channel, count] : channel_message_counts_) {
    statistics.put<uint16_t>(channel);
    statistics.put<uint64_t>(count);
  }
  statistics.end_u32_length(counts_at);
  statistics.end_record(statistics_at);
  group(Op::Statistics, statistics.bytes());
  ByteWriter chunk_indexes;
  for (const ChunkIndexEntry& entry : chunk_indexes_) {
    const std::size_t at = chunk_indexes.begin_record(Op::ChunkIndex);
    chunk_indexes.put<uint64_t>(entry.start_ns);
    chunk_indexes.put<uint64_t>(entry.end_ns);
    chunk_indexes.put<uint64_t>(entry.record_offset);
    chunk_indexes.put<uint64_t>(entry.record_bytes);
    const std::size_t map_at = chunk_indexes.begin_u32_length();
    for (const auto& [channel, offset] : entry.message_index_offsets) {
      chunk_indexes.put<uint16_t>(channel);
      chunk_indexes.put<uint64_t>(offset);
    }
    chunk_indexes.end_u32_length(map_at);
    chunk_indexes.put<uint64_t>(entry.message_index_bytes);
    chunk_indexes.str(mcap::compression_record_name(options_.compression));
    chunk_indexes.put<uint64_t>(entry.compressed_bytes);
    chunk_indexes.put<uint64_t>(entry.plain_bytes);
    chunk_indexes.end_record(at);
  }
  group(Op::ChunkIndex, chunk_indexes.bytes());

  const uint64_t summary_offset_start = offset_;
  ByteWriter offsets;
  for (const Group& g : groups) {
    const std::size_t at = offsets.begin_record(Op::SummaryOffset);
    offsets.put<uint8_t>(static_cast<uint8_t>(g.op));
    offsets.put<uint64_t>(g.start);
    offsets.put<uint64_t>(g.bytes);
    offsets.end_record(at);
  }
  append(offsets.bytes());

  // The footer's CRC covers the summary, the summary offsets and the footer up to the CRC itself.
  ByteWriter footer;
  const std::size_t footer_at = footer.begin_record(Op::Footer);
  footer.put<uint64_t>(summary_start);
  footer.put<uint64_t>(summary_offset_start);
  footer.put<uint32_t>(0);
  footer.end_record(footer_at);
  const std::span<const uint8_t> before_crc(footer.bytes().data(), footer.size() - 4);
  footer.patch<uint32_t>(footer.size() - 4, mcap::crc32(before_crc, data_crc_));
  append(footer.bytes());
  append(mcap::kMagic);

  if (std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0) {
    throw make_error("{}: cannot write {}: {}", path_.string(), temporary_.string(), std::strerror(errno));
  }
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0)
    throw make_error("{}: cannot write {}: {}", path_.string(), temporary_.string(), std::strerror(errno));
  std::error_code ec;
  fs::rename(temporary_, path_, ec);
  if (ec) throw make_error("{}: cannot rename {} into place: {}", path_.string(), temporary_.string(), ec.message());
  finished_ = true;
}

}  // namespace vkvio::io
