// SPDX-License-Identifier: BSD-3-Clause
// Writes an MCAP file (https://mcap.dev/spec): Header, Schema and Channel records, Messages in
// chunks (zstd, lz4 or plain) each followed by its Message Index records, Data End, then a summary
// section (schemas, channels, Statistics, Chunk Index records), Summary Offset records and the
// Footer, with CRCs of the chunks and of the data and summary sections. That is the layout
// rosbag2's MCAP storage writes, so `ros2 bag play`, Foxglove Studio and the mcap CLI read it
// and seek in it. The file is written under a hidden temporary name beside the target and renamed
// into place by finish(): a writer destroyed first (an error, a signal) leaves no file.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkvio/io/mcap_records.hpp"

namespace vkvio::io {

struct McapWriterOptions {
  mcap::Compression compression = mcap::Compression::Zstd;
  /// A chunk is closed once its uncompressed records reach this size.
  std::size_t chunk_bytes = std::size_t{4} << 20;
  std::string profile = "ros2";
};

class McapWriter {
 public:
  /// Throws vkvio::Error naming the file when its temporary cannot be created.
  McapWriter(std::filesystem::path path, McapWriterOptions options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A schema (e.g. name "sensor_msgs/msg/Image", encoding "ros2msg", the concatenated .msg text); ids from 1.
  uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel on `topic` with messages of `message_encoding` ("cdr") described by `schema_id`.
  uint16_t add_channel(std::string_view topic, std::string_view message_encoding, uint16_t schema_id);
  /// Messages must come in log-time order per channel for players; any order is valid MCAP.
  void write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns, std::span<const uint8_t> data);
  /// Writes the summary and the footer and renames the file into place. Throws vkvio::Error
  /// naming the file on a failed write.
  void finish();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndexEntry {
    uint64_t start_ns = 0;
    uint64_t end_ns = 0;
    uint64_t record_offset = 0;
    uint64_t record_bytes = 0;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_bytes = 0;
    uint64_t compressed_bytes = 0;
    uint64_t plain_bytes = 0;
  };

  void append(std::span<const uint8_t> bytes);
  void flush_chunk();

  std::filesystem::path path_;
  std::filesystem::path temporary_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;    ///< bytes written so far
  uint32_t data_crc_ = 0;  ///< of everything written before the Data End record
  bool finished_ = false;

  mcap::ByteWriter schemas_;   ///< the Schema records, repeated in the summary
  mcap::ByteWriter channels_;  ///< the Channel records, repeated in the summary
  uint16_t next_schema_ = 1;
  uint16_t next_channel_ = 0;

  mcap::ByteWriter chunk_;  ///< the open chunk's uncompressed records
  uint64_t chunk_start_ns_ = UINT64_MAX;
  uint64_t chunk_end_ns_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  ///< channel → (log time, offset)
  std::vector<ChunkIndexEntry> chunk_indexes_;

  uint64_t message_count_ = 0;
  uint64_t start_ns_ = UINT64_MAX;
  uint64_t end_ns_ = 0;
  std::map<uint16_t, uint64_t> channel_message_counts_;
};

}  // namespace vkvio::io
