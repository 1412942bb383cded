// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/ros2_bag_db.hpp"

#include <algorithm>

#include "vkvio/core/error.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/yaml_field.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

/// Owns a prepared statement.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const fs::path& file) {
    if (sqlite3_prepare_v2(db, sql, -1, &statement_, nullptr) != SQLITE_OK) {
      const std::string message = sqlite3_errmsg(db);
      sqlite3_finalize(statement_);
      throw make_error("{}: cannot query it ({}): {} (a damaged file, or not a rosbag2 SQLite file)", file.string(),
                       sql, message);
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return statement_; }

 private:
  sqlite3_stmt* statement_ = nullptr;
};

std::string column_text(sqlite3_stmt* statement, int column) {
  const unsigned char* text = sqlite3_column_text(statement, column);
  return text == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(text));
}

}  // namespace

Ros2BagMetadata read_ros2_bag_metadata(const fs::path& folder) {
  const fs::path path = folder / "metadata.yaml";
  if (!is_file_noexcept(path)) throw make_error("{}: not a ROS 2 bag: metadata.yaml not found", folder.string());
  const detail::YamlField root = detail::YamlField::load(path);
  const detail::YamlField info = root["rosbag2_bagfile_information"];
  Ros2BagMetadata metadata;
  metadata.storage = info["storage_identifier"].string();
  if (metadata.storage != "sqlite3" && metadata.storage != "mcap") {
    throw make_error("{}: storage_identifier '{}' is not supported (expected sqlite3 or mcap)", path.string(),
                     metadata.storage);
  }
  if (info.has("compression_format") && !info["compression_format"].string().empty()) {
    throw make_error(
        "{}: compression_format '{}': compressed ROS 2 bags are not supported (MCAP's own chunk "
        "compression is)",
        path.string(), info["compression_format"].string());
  }
  const detail::YamlField files = info["relative_file_paths"];
  const std::size_t n = files.sequence_size();
  if (n == 0) throw make_error("{}: relative_file_paths lists no file", path.string());
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path file = folder / files[i].string();
    if (!is_file_noexcept(file)) throw make_error("{}: listed in {} but not found", file.string(), path.string());
    metadata.files.push_back(file);
  }
  return metadata;
}

Ros2BagDb::Ros2BagDb(const fs::path& folder, const Ros2BagMetadata& metadata)
    : folder_(folder), name_(folder.string()) {
  if (metadata.storage != "sqlite3") {
    throw make_error("{}: storage_identifier is {}, not sqlite3 (open the folder with open_bag)", name_,
                     metadata.storage);
  }
  for (const fs::path& path : metadata.files) {
    DbFile file;
    file.path = path;
    files_.push_back(std::move(file));
  }
  for (DbFile& file : files_) open_file(file);
}

Ros2BagDb::~Ros2BagDb() = default;

void Ros2BagDb::open_file(DbFile& file) {
  if (!is_file_noexcept(file.path)) {
    throw make_error("{}: listed in {} but not found", file.path.string(), (folder_ / "metadata.yaml").string());
  }
  sqlite3* db = nullptr;
  const int opened = sqlite3_open_v2(file.path.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr);
  file.db.reset(db);
  if (opened != SQLITE_OK) {
    const std::string message = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    throw make_error("{}: cannot open SQLite file: {}", file.path.string(), message);
  }
  const Statement statement(db, "SELECT id, name, type, serialization_format FROM topics", file.path);
  int rc = SQLITE_OK;
  while ((rc = sqlite3_step(statement.get())) == SQLITE_ROW) {
    const int64_t id = sqlite3_column_int64(statement.get(), 0);
    BagTopic topic{column_text(statement.get(), 1), column_text(statement.get(), 2)};
    const std::string serialization = column_text(statement.get(), 3);
    if (serialization != "cdr") {
      throw make_error("{}: topic {} has serialization_format '{}' (expected cdr)", file.path.string(), topic.name,
                       serialization);
    }
    const auto known =
        std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& t) { return t.name == topic.name; });
    file.topic_of_id[id] = static_cast<std::size_t>(known - topics_.begin());
    if (known == topics_.end()) topics_.push_back(std::move(topic));
  }
  if (rc != SQLITE_DONE) {
    throw make_error("{}: cannot read the topics table: {}", file.path.string(), sqlite3_errmsg(db));
  }
}

BagScanResult Ros2BagDb::scan(const std::function<bool(std::size_t)>& wanted,
                              const std::function<void(const BagMessage&)>& on_message,
                              const std::function<void(uint64_t, uint64_t)>& progress) {
  BagScanResult result;
  // Message ids grow from 1 in each file: the largest id is a count that costs no table scan.
  uint64_t total = 0;
  for (DbFile& file : files_) {
    const Statement count(file.db.get(), "SELECT MAX(id) FROM messages", file.path);
    if (sqlite3_step(count.get()) == SQLITE_ROW) total += static_cast<uint64_t>(sqlite3_column_int64(count.get(), 0));
  }
  uint64_t done = 0;
  for (std::size_t f = 0; f < files_.size(); ++f) {
    DbFile& file = files_[f];
    // Row order is recording order; ORDER BY timestamp would make SQLite sort the blobs too.
    const Statement statement(file.db.get(), "SELECT id, topic_id, timestamp, data FROM messages ORDER BY id",
                              file.path);
    int64_t last_id = -1;
    int rc = SQLITE_OK;
    while ((rc = sqlite3_step(statement.get())) == SQLITE_ROW) {
      last_id = sqlite3_column_int64(statement.get(), 0);
      if (++done % 256 == 0) progress(done, total);
      const int64_t topic_id = sqlite3_column_int64(statement.get(), 1);
      const auto topic = file.topic_of_id.find(topic_id);
      if (topic == file.topic_of_id.end()) {
        result.complete = false;
        result.stopped_reason = fmt::format("{}: message id {} has topic_id {} that the topics table lacks",
                                            file.path.string(), last_id, topic_id);
        return result;
      }
      if (!wanted(topic->second)) continue;
      BagMessage message;
      message.topic = topic->second;
      message.receive_t_ns = sqlite3_column_int64(statement.get(), 2);
      const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(statement.get(), 3));
      const int bytes = sqlite3_column_bytes(statement.get(), 3);
      message.bytes = std::span<const uint8_t>(data, data == nullptr ? 0 : static_cast<std::size_t>(bytes));
      message.ref.a = f;
      message.ref.b = static_cast<uint64_t>(last_id);
      message.ref.length = static_cast<uint32_t>(bytes);
      on_message(message);
    }
    if (rc != SQLITE_DONE) {
      result.complete = false;
      result.stopped_reason = last_id < 0 ? fmt::format("{}: cannot read the messages table: {}", file.path.string(),
                                                        sqlite3_errmsg(file.db.get()))
                                          : fmt::format("{}: stopped after message id {}: {}", file.path.string(),
                                                        last_id, sqlite3_errmsg(file.db.get()));
      return result;
    }
  }
  progress(total, total);
  return result;
}

std::vector<uint8_t> Ros2BagDb::read(const BagMessageRef& ref) const {
  VKVIO_ENSURE(ref.a < files_.size(), "file {} of {}", ref.a, files_.size());
  const DbFile& file = files_[ref.a];
  // One connection per file, opened without SQLite's own mutex: reads are serialised here.
  const std::lock_guard lock(read_mutex_);
  const Statement statement(file.db.get(), "SELECT data FROM messages WHERE id = ?", file.path);
  sqlite3_bind_int64(statement.get(), 1, static_cast<sqlite3_int64>(ref.b));
  if (sqlite3_step(statement.get()) != SQLITE_ROW) {
    throw make_error("{}: cannot read message id {}: {}", file.path.string(), ref.b, sqlite3_errmsg(file.db.get()));
  }
  const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(statement.get(), 0));
  const int bytes = sqlite3_column_bytes(statement.get(), 0);
  return std::vector<uint8_t>(data, data + bytes);
}

}  // namespace vkvio::io
