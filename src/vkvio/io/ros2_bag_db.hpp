// SPDX-License-Identifier: BSD-3-Clause
// A ROS 2 bag: a folder with metadata.yaml and one or more SQLite .db3 files (rosbag2's sqlite3
// storage: tables topics(id, name, type, serialization_format, …) and messages(id, topic_id,
// timestamp, data) with CDR-serialized data). Read through libsqlite3. A folder with MCAP storage
// is read by McapFile (open_bag chooses); compressed bags are refused with a message saying so.
#pragma once

#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "vkvio/io/bag_source.hpp"

namespace vkvio::io {

/// What a rosbag2 folder's metadata.yaml says about its files.
struct Ros2BagMetadata {
  std::string storage;                       ///< storage_identifier: "sqlite3" or "mcap"
  std::vector<std::filesystem::path> files;  ///< relative_file_paths, joined to the folder
};

/// Reads `folder`/metadata.yaml. Throws vkvio::Error naming the file and key when it is missing
/// or malformed, lists no file, names a storage other than sqlite3 and mcap, or a compression.
Ros2BagMetadata read_ros2_bag_metadata(const std::filesystem::path& folder);

class Ros2BagDb final : public BagSource {
 public:
  /// `folder` holds metadata.yaml. Throws vkvio::Error naming the file and key when metadata.yaml
  /// is missing or malformed, its storage is not sqlite3, or a .db3 file cannot be opened.
  explicit Ros2BagDb(const std::filesystem::path& folder) : Ros2BagDb(folder, read_ros2_bag_metadata(folder)) {}
  Ros2BagDb(const std::filesystem::path& folder, const Ros2BagMetadata& metadata);
  ~Ros2BagDb() override;
  Ros2BagDb(const Ros2BagDb&) = delete;
  Ros2BagDb& operator=(const Ros2BagDb&) = delete;

  [[nodiscard]] RosWireFormat wire_format() const override { return RosWireFormat::Cdr; }
  [[nodiscard]] const std::string& name() const override { return name_; }
  [[nodiscard]] const std::vector<BagTopic>& topics() const override { return topics_; }
  BagScanResult scan(const std::function<bool(std::size_t topic)>& wanted,
                     const std::function<void(const BagMessage&)>& on_message,
                     const std::function<void(uint64_t done, uint64_t total)>& progress) override;
  [[nodiscard]] std::vector<uint8_t> read(const BagMessageRef& ref) const override;

 private:
  /// Closes a connection (also one whose opening failed: SQLite allocates it even then).
  struct CloseDb {
    void operator()(sqlite3* db) const { sqlite3_close(db); }
  };
  struct DbFile {
    std::filesystem::path path;
    /// Owned, so that a constructor that throws half-way (a damaged .db3, a missing one after an
    /// opened one) still closes the files it opened.
    std::unique_ptr<sqlite3, CloseDb> db;
    std::map<int64_t, std::size_t> topic_of_id;  ///< the file's topics.id → index into topics_
  };
  void open_file(DbFile& file);

  std::filesystem::path folder_;
  std::string name_;
  std::vector<DbFile> files_;
  std::vector<BagTopic> topics_;
  mutable std::mutex read_mutex_;
};

}  // namespace vkvio::io
