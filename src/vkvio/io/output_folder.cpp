// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/io/checked_file.hpp"

namespace vkvio::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLockFileName = ".vkvio.lock";
constexpr const char* kTreeName = ".vkvio-staging.tmp";

/// Where an older folder of the same name waits while the new one is renamed into its place.
fs::path set_aside_path_of(const fs::path& path) {
  return path.parent_path() / fmt::format(".{}.old.tmp", path.filename().string());
}

void remove_quietly(const fs::path& path) noexcept {
  std::error_code ec;
  fs::remove_all(path, ec);
}

/// Renames `temporary` to `path`; a folder already at `path` is replaced (set aside, then removed).
void rename_into_place(const fs::path& temporary, const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(temporary, ec) && fs::is_directory(path, ec)) {
    const fs::path old = set_aside_path_of(path);
    remove_quietly(old);
    fs::rename(path, old, ec);
    if (ec)
      throw make_error("{}: cannot move the older folder aside to {}: {}", path.string(), old.string(), ec.message());
    fs::rename(temporary, path, ec);
    if (ec) {
      std::error_code back;
      fs::rename(old, path, back);
      throw make_error("{}: cannot rename {} into place: {}", path.string(), temporary.string(), ec.message());
    }
    remove_quietly(old);
    return;
  }
  fs::rename(temporary, path, ec);
  if (ec) throw make_error("{}: cannot rename {} into place: {}", path.string(), temporary.string(), ec.message());
}

std::string read_lock_holder(const fs::path& lock_file) {
  std::ifstream in(lock_file);
  std::string pid, command;
  in >> pid;
  std::getline(in, command);
  const bool numeric = !pid.empty() && std::all_of(pid.begin(), pid.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!numeric) return "its PID is not known yet";
  const auto first = command.find_first_not_of(' ');
  return first == std::string::npos ? fmt::format("PID {}", pid)
                                    : fmt::format("PID {}, {}", pid, command.substr(first));
}

}  // namespace

fs::path temporary_path_of(const fs::path& path) {
  return path.parent_path() / fmt::format(".{}.tmp", path.filename().string());
}

OutputFolder::OutputFolder(fs::path dir, std::string command) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) {
    throw make_error("{}: the output path exists and is not a folder", dir_.string());
  }
  fs::create_directories(dir_, ec);
  if (ec) throw make_error("{}: cannot create the output folder: {}", dir_.string(), ec.message());
  lock(command);
}

void OutputFolder::lock(const std::string& command) {
  dir_fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd_ < 0) throw make_error("{}: cannot open the output folder: {}", dir_.string(), std::strerror(errno));
  if (::flock(dir_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error_number = errno;
    if (error_number == EWOULDBLOCK) {
      ::close(std::exchange(dir_fd_, -1));
      throw make_error(
          "{}: another vkvio is writing into this folder ({}); wait for it to end or choose another "
          "output folder",
          dir_.string(), read_lock_holder(dir_ / kLockFileName));
    }
    // A file system without locks (some network mounts): the outputs are still staged.
    warnings_.push_back(
        fmt::format("{}: cannot lock the output folder ({}); two writers into it at once are not "
                    "detected",
                    dir_.string(), std::strerror(error_number)));
    return;
  }
  try {
    write_file_checked(dir_ / kLockFileName, fmt::format("{} {}\n", ::getpid(), command));
    wrote_lock_file_ = true;
  } catch (const Error&) {
    // Not writable: check_writable() says so with the folder's name; the lock itself holds.
  }
}

OutputFolder::OutputFolder(OutputFolder&& other) noexcept
    : dir_(std::move(other.dir_)),
      dir_fd_(std::exchange(other.dir_fd_, -1)),
      wrote_lock_file_(std::exchange(other.wrote_lock_file_, false)),
      staged_(std::move(other.staged_)),
      tree_(std::move(other.tree_)),
      warnings_(std::move(other.warnings_)) {
  other.staged_.clear();
  other.tree_.clear();
}

OutputFolder::~OutputFolder() {
  discard();
  if (wrote_lock_file_) {
    std::error_code ec;
    fs::remove(dir_ / kLockFileName, ec);  // before the lock goes: the next writer writes its own
  }
  if (dir_fd_ >= 0) ::close(dir_fd_);
}

std::vector<fs::path> OutputFolder::remove_stale_temporaries(const std::vector<std::string>& names) {
  std::vector<fs::path> removed;
  std::vector<fs::path> candidates{dir_ / kTreeName};
  for (const std::string& name : names) {
    candidates.push_back(temporary_path_of(dir_ / name));
    candidates.push_back(set_aside_path_of(dir_ / name));
  }
  for (const fs::path& path : candidates) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(path, ec))) continue;
    fs::remove_all(path, ec);
    if (ec) throw make_error("{}: cannot remove a temporary left by an earlier vkvio: {}", path.string(), ec.message());
    removed.push_back(path);
  }
  return removed;
}

void OutputFolder::check_writable() const {
  const fs::path probe = dir_ / ".vkvio_write_probe";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw make_error("{}: the output folder is not writable ({})", dir_.string(), std::strerror(errno));
  const bool wrote = ::write(fd, "probe", 5) == 5;
  const int error_number = errno;
  ::close(fd);
  std::error_code ec;
  fs::remove(probe, ec);
  if (!wrote)
    throw make_error("{}: the output folder is not writable ({})", dir_.string(), write_error_reason(error_number));
  if (ec) throw make_error("{}: cannot remove the write probe {}: {}", dir_.string(), probe.string(), ec.message());
}

fs::path OutputFolder::stage(const std::string& name, bool folder) {
  const fs::path final_path = dir_ / name;
  const fs::path temporary = temporary_path_of(final_path);
  std::error_code ec;
  fs::create_directories(final_path.parent_path(), ec);
  if (ec) throw make_error("{}: cannot create folder: {}", final_path.parent_path().string(), ec.message());
  remove_quietly(temporary);
  if (folder) {
    fs::create_directory(temporary, ec);
    if (ec) throw make_error("{}: cannot create folder: {}", temporary.string(), ec.message());
  }
  staged_.emplace_back(temporary, final_path);
  return temporary;
}

fs::path OutputFolder::stage_tree() {
  if (!tree_.empty()) return tree_;
  const fs::path tree = dir_ / kTreeName;
  remove_quietly(tree);
  std::error_code ec;
  fs::create_directory(tree, ec);
  if (ec) throw make_error("{}: cannot create folder: {}", tree.string(), ec.message());
  tree_ = tree;
  return tree_;
}

void OutputFolder::commit(const std::vector<std::string>& last) {
  for (const auto& [temporary, final_path] : staged_) rename_into_place(temporary, final_path);
  staged_.clear();
  if (tree_.empty()) return;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(tree_)) {
    const std::string name = entry.path().filename().string();
    if (std::find(last.begin(), last.end(), name) == last.end()) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  for (const std::string& name : last) {
    std::error_code ec;
    if (fs::exists(tree_ / name, ec)) names.push_back(name);
  }
  for (const std::string& name : names) rename_into_place(tree_ / name, dir_ / name);
  remove_quietly(tree_);
  tree_.clear();
}

void OutputFolder::discard() noexcept {
  for (const auto& [temporary, final_path] : staged_) remove_quietly(temporary);
  staged_.clear();
  if (!tree_.empty()) remove_quietly(tree_);
  tree_.clear();
}

}  // namespace vkvio::io
