// SPDX-License-Identifier: BSD-3-Clause
// An MCAP file (or the .mcap files of a rosbag2 folder with storage_identifier mcap) as a bag:
// our own reader of the open format (https://mcap.dev/spec). It walks the records from the start,
// as the ROS 1 reader does, rather than trusting the summary at the end, so that a recording that
// was cut off (no summary, no footer) or damaged yields every message before the damage and says
// where it stopped. Chunks may be stored plain, zstd- or lz4-compressed; their CRC is checked when
// the writer stored one. Messages must be ROS 2 CDR (message_encoding "cdr", the ros2 profile).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "vkvio/io/bag_source.hpp"
#include "vkvio/io/mcap_records.hpp"

namespace vkvio::io {

class McapFile final : public BagSource {
 public:
  /// Reads `paths` in order as one bag called `name` (the file, or the rosbag2 folder). Throws
  /// vkvio::Error naming the file when one cannot be opened or does not start with the MCAP magic.
  McapFile(std::vector<std::filesystem::path> paths, std::string name);
  explicit McapFile(const std::filesystem::path& path) : McapFile({path}, path.string()) {}
  ~McapFile() override;
  McapFile(const McapFile&) = delete;
  McapFile& operator=(const McapFile&) = delete;

  [[nodiscard]] RosWireFormat wire_format() const override { return RosWireFormat::Cdr; }
  [[nodiscard]] const std::string& name() const override { return name_; }
  [[nodiscard]] const std::vector<BagTopic>& topics() const override { return topics_; }
  /// Throws vkvio::Error when a wanted topic's channel is not CDR-encoded; damage stops the scan.
  BagScanResult scan(const std::function<bool(std::size_t topic)>& wanted,
                     const std::function<void(const BagMessage&)>& on_message,
                     const std::function<void(uint64_t done, uint64_t total)>& progress) override;
  [[nodiscard]] std::vector<uint8_t> read(const BagMessageRef& ref) const override;

  /// The message encoding of each topic, as its (first) channel declared it.
  [[nodiscard]] const std::string& topic_encoding(std::size_t topic) const { return topic_encodings_.at(topic); }

 private:
  struct File {
    std::filesystem::path path;
    int fd = -1;
    uint64_t size = 0;
  };
  /// A run of plain bytes that messages point into: a whole file (messages outside chunks) or a chunk.
  struct Block {
    std::size_t file = 0;
    uint64_t data_offset = 0;  ///< of the stored bytes in the file
    uint64_t stored_bytes = 0;
    uint64_t plain_bytes = 0;
    mcap::Compression compression = mcap::Compression::None;
    uint64_t record_offset = 0;  ///< of the Chunk record, for messages
  };
  struct ScanContext;

  void read_at(const File& file, uint64_t offset, uint8_t* out, std::size_t count) const;
  [[nodiscard]] std::vector<uint8_t> block_plain_bytes(const Block& block) const;
  /// Returns an empty string or where the file's scan stopped.
  std::string scan_file(std::size_t file_index, ScanContext& context);
  /// Handles one Schema/Channel/Message record; returns an empty string or why it is malformed.
  std::string handle_record(mcap::Op op, std::span<const uint8_t> content, std::size_t block, uint64_t content_offset,
                            ScanContext& context);
  std::string scan_chunk(std::size_t file_index, uint64_t record_offset, std::span<const uint8_t> content,
                         uint64_t content_offset, bool cut_off, ScanContext& context);

  std::string name_;
  std::vector<File> files_;
  std::vector<Block> blocks_;
  std::vector<BagTopic> topics_;
  std::vector<std::string> topic_encodings_;
  std::map<std::pair<std::size_t, uint16_t>, std::string> schema_names_;      ///< (file, schema id)
  std::map<std::pair<std::size_t, uint16_t>, std::size_t> topic_of_channel_;  ///< (file, channel id)
  std::map<std::pair<std::size_t, uint16_t>, std::string> channel_encodings_;

  // The last decompressed chunk: consecutive frames usually lie in the same chunk.
  mutable std::mutex cache_mutex_;
  mutable std::size_t cached_block_ = SIZE_MAX;
  mutable std::vector<uint8_t> cached_plain_;
};

}  // namespace vkvio::io
