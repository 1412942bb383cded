// SPDX-License-Identifier: BSD-3-Clause
// A ROS 1 bag (format 2.0: "#ROSBAG V2.0" then records of header fields and data; messages and
// connection records inside chunks stored plain, bz2- or lz4-compressed). Read with our own
// parser of the published format rather than Debian's librosbag-storage: that library opens a bag
// through the index at its end, so it cannot read a bag whose recording was cut off (no index)
// and, being a catkin package, would pull Boost, console_bridge and pluginlib into every program
// that links vkvio. The parser walks the records from the start, so a truncated or corrupt bag
// yields every message before the damage.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "vkvio/io/bag_source.hpp"

namespace vkvio::io {

class Ros1BagFile final : public BagSource {
 public:
  /// Throws vkvio::Error when the file is missing or does not start with "#ROSBAG V2.0".
  explicit Ros1BagFile(const std::filesystem::path& path);
  ~Ros1BagFile() override;
  Ros1BagFile(const Ros1BagFile&) = delete;
  Ros1BagFile& operator=(const Ros1BagFile&) = delete;

  [[nodiscard]] RosWireFormat wire_format() const override { return RosWireFormat::Ros1; }
  [[nodiscard]] const std::string& name() const override { return name_; }
  [[nodiscard]] const std::vector<BagTopic>& topics() const override { return topics_; }
  BagScanResult scan(const std::function<bool(std::size_t topic)>& wanted,
                     const std::function<void(const BagMessage&)>& on_message,
                     const std::function<void(uint64_t done, uint64_t total)>& progress) override;
  [[nodiscard]] std::vector<uint8_t> read(const BagMessageRef& ref) const override;

 private:
  enum class Compression { None, Bz2, Lz4 };
  struct Chunk {
    uint64_t data_offset = 0;   ///< in the file
    uint64_t stored_bytes = 0;  ///< as stored (compressed); for a cut-off plain chunk, what the file holds
    uint64_t plain_bytes = 0;   ///< uncompressed size
    Compression compression = Compression::None;
  };

  void read_at(uint64_t offset, uint8_t* out, std::size_t count) const;
  [[nodiscard]] std::vector<uint8_t> chunk_plain_bytes(const Chunk& chunk, uint64_t chunk_record_offset) const;
  /// Walks a chunk's records; returns an empty string or where it stopped.
  std::string scan_chunk(std::size_t chunk_index, uint64_t chunk_record_offset, std::span<const uint8_t> plain,
                         bool cut_off, const std::function<bool(std::size_t)>& wanted,
                         const std::function<void(const BagMessage&)>& on_message);
  void add_connection(uint32_t conn, const std::string& topic, const std::string& type);

  std::filesystem::path path_;
  std::string name_;
  int fd_ = -1;
  uint64_t file_size_ = 0;
  std::vector<BagTopic> topics_;
  std::map<uint32_t, std::size_t> topic_of_connection_;
  std::vector<Chunk> chunks_;
  std::vector<uint64_t> chunk_record_offsets_;

  // The last decompressed chunk: consecutive frames usually lie in the same chunk.
  mutable std::mutex cache_mutex_;
  mutable std::size_t cached_chunk_ = SIZE_MAX;
  mutable std::vector<uint8_t> cached_plain_;
};

}  // namespace vkvio::io
