// SPDX-License-Identifier: BSD-3-Clause
// Ros2BagDb's refusals of damaged bags. Under the ASan build (LeakSanitizer on) these also check
// that a constructor which throws half-way closes the SQLite files it had opened.
#include "vkvio/io/ros2_bag_db.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

namespace fs = std::filesystem;

void write_metadata(const fs::path& folder, const std::vector<std::string>& files) {
  std::ofstream out(folder / "metadata.yaml");
  out << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  relative_file_paths:\n";
  for (const std::string& f : files) out << "    - " << f << "\n";
  out << "  compression_format: \"\"\n  compression_mode: \"\"\n";
}

/// A .db3 with rosbag2's topics table holding one topic of the given serialization format.
void write_db(const fs::path& path, const std::string& serialization) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  const std::string sql =
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT, serialization_format TEXT);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER, data BLOB);"
      "INSERT INTO topics VALUES(1, '/imu0', 'sensor_msgs/msg/Imu', '" +
      serialization + "');";
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  sqlite3_free(error);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK);
}

std::string error_of(const fs::path& folder) {
  try {
    const Ros2BagDb bag(folder);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Ros2BagDb, OpensAGoodFileAndListsItsTopic) {
  const fs::path folder = test::make_temp_dir("ros2_good");
  write_metadata(folder, {"a_0.db3"});
  write_db(folder / "a_0.db3", "cdr");
  const Ros2BagDb bag(folder);
  ASSERT_EQ(bag.topics().size(), 1u);
  EXPECT_EQ(bag.topics()[0].name, "/imu0");
  fs::remove_all(folder);
}

TEST(Ros2BagDb, RefusesAFileThatIsNotADatabaseNamingIt) {
  const fs::path folder = test::make_temp_dir("ros2_not_db");
  write_metadata(folder, {"a_0.db3"});
  std::ofstream(folder / "a_0.db3") << "this is not an SQLite file, but long enough to have a header........";
  const std::string error = error_of(folder);
  EXPECT_NE(error.find("a_0.db3"), std::string::npos) << error;
  EXPECT_NE(error.find("cannot query it"), std::string::npos) << error;
  fs::remove_all(folder);
}

TEST(Ros2BagDb, RefusesAMissingSecondFileAfterOpeningTheFirst) {
  const fs::path folder = test::make_temp_dir("ros2_second_missing");
  write_metadata(folder, {"a_0.db3", "a_1.db3"});
  write_db(folder / "a_0.db3", "cdr");
  const std::string error = error_of(folder);
  EXPECT_NE(error.find("a_1.db3"), std::string::npos) << error;
  EXPECT_NE(error.find("not found"), std::string::npos) << error;
  fs::remove_all(folder);
}

TEST(Ros2BagDb, RefusesATopicThatIsNotCdr) {
  const fs::path folder = test::make_temp_dir("ros2_not_cdr");
  write_metadata(folder, {"a_0.db3"});
  write_db(folder / "a_0.db3", "json");
  const std::string error = error_of(folder);
  EXPECT_NE(error.find("serialization_format 'json'"), std::string::npos) << error;
  fs::remove_all(folder);
}

}  // namespace
}  // namespace vkvio::io
