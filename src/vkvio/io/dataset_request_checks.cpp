// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_request_checks.hpp"

#include <fmt/format.h>

#include <set>
#include <system_error>
#include <unordered_set>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

namespace fs = std::filesystem;

enum class PathKind { Missing, Ros1Bag, Ros2Folder, Ros2Database, Mcap, Folder, File };

PathKind kind_of(const fs::path& path) {
  std::error_code ec;
  const std::string ext = path.extension().string();
  if (!fs::exists(path, ec)) return PathKind::Missing;
  if (fs::is_directory(path, ec))
    return fs::is_regular_file(path / "metadata.yaml", ec) ? PathKind::Ros2Folder : PathKind::Folder;
  if (ext == ".bag") return PathKind::Ros1Bag;
  if (ext == ".db3") return PathKind::Ros2Database;
  if (ext == ".mcap") return PathKind::Mcap;
  return PathKind::File;
}

bool is_bag(PathKind kind) {
  return kind == PathKind::Ros1Bag || kind == PathKind::Ros2Folder || kind == PathKind::Ros2Database ||
         kind == PathKind::Mcap;
}

/// later − earlier in seconds, in double: a ROS 2 bag's receive stamps are any int64 (SQLite),
/// and their difference as int64 can overflow.
double gap_s(int64_t later_ns, int64_t earlier_ns) {
  return (static_cast<double>(later_ns) - static_cast<double>(earlier_ns)) * 1e-9;
}

}  // namespace

std::string describe_dataset_path(const fs::path& path) {
  switch (kind_of(path)) {
    case PathKind::Missing: return "not there";
    case PathKind::Ros1Bag: return "a ROS 1 bag file";
    case PathKind::Ros2Folder: return "a ROS 2 bag folder (metadata.yaml)";
    case PathKind::Ros2Database: return "a ROS 2 bag database (.db3)";
    case PathKind::Mcap: return "an MCAP bag";
    case PathKind::Folder: return "a dataset folder";
    case PathKind::File: return "a file that is neither a bag nor a folder";
  }
  return "unknown";
}

void check_dataset_request(const fs::path& root, DatasetFormat format, const BagOptions& options) {
  const PathKind kind = kind_of(root);
  if (kind == PathKind::Missing) return;  // the reader names what it looked for
  const std::string what = describe_dataset_path(root);
  const std::string name(dataset_format_name(format));
  if (format == DatasetFormat::Ros1Bag && kind != PathKind::Ros1Bag) {
    throw make_error("{}: --format ros1-bag, but this is {} ({})", root.string(), what,
                     kind == PathKind::Ros2Folder || kind == PathKind::Ros2Database
                         ? "give --format ros2-bag or leave --format out"
                         : "leave --format out");
  }
  if (format == DatasetFormat::Ros2Bag && kind != PathKind::Ros2Folder && kind != PathKind::Ros2Database) {
    throw make_error("{}: --format ros2-bag, but this is {} ({})", root.string(), what,
                     kind == PathKind::Ros1Bag ? "give --format ros1-bag or leave --format out" : "leave --format out");
  }
  const bool folder_format =
      format != DatasetFormat::Auto && format != DatasetFormat::Ros1Bag && format != DatasetFormat::Ros2Bag;
  if (folder_format && is_bag(kind)) {
    throw make_error("{}: --format {} reads a dataset folder, but this is {} (leave --format out for a bag)",
                     root.string(), name, what);
  }
  const bool bag = is_bag(kind) || format == DatasetFormat::Ros1Bag || format == DatasetFormat::Ros2Bag;
  if (!bag && !options.topics.empty()) {
    throw make_error("{}: --topics selects the topics of a ROS bag, but this is {}", root.string(), what);
  }
  if (!bag && options.stamps == BagStamps::Bag) {
    throw make_error("{}: --stamps bag picks a ROS bag's receive times, but this is {}", root.string(), what);
  }
  std::set<std::string> seen;
  for (const std::string& topic : options.topics) {
    if (topic.empty()) throw make_error("{}: --topics holds an empty topic name (a stray comma?)", root.string());
    if (!seen.insert(topic).second) {
      throw make_error("{}: --topics names {} twice (give the IMU topic once and each camera's image topic once)",
                       root.string(), topic);
    }
  }
}

void check_stamps_in_order(const std::string& bag, const std::string& topic, const std::vector<int64_t>& stamps_ns,
                           bool header_stamps) {
  // A stamp seen before is a message stored twice (dropped and reported by the reader), not time
  // going back.
  std::unordered_set<int64_t> seen;
  seen.reserve(stamps_ns.size());
  int64_t latest = stamps_ns.empty() ? 0 : stamps_ns.front();
  if (!stamps_ns.empty()) seen.insert(latest);
  for (std::size_t i = 1; i < stamps_ns.size(); ++i) {
    if (!seen.insert(stamps_ns[i]).second) continue;
    if (stamps_ns[i] >= latest) {
      latest = stamps_ns[i];
      continue;
    }
    throw make_error(
        "{}: {} goes back in time at its message {}: stamp {} ns is {:.6f} s before an earlier one's "
        "({} ns){}",
        bag, topic, i, stamps_ns[i], gap_s(latest, stamps_ns[i]), latest,
        header_stamps ? "; a sensor clock that jumped? --stamps bag uses the recorder's receive times" : "");
  }
}

}  // namespace vkvio::io
