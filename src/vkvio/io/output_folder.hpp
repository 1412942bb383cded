// SPDX-License-Identifier: BSD-3-Clause
// The one way every command writes its outputs (run, track, simulate, convert, bench, ...):
//   - the folder is locked for the writer's lifetime (flock(2) on the folder itself, released by
//     the kernel when the process dies, so a SIGKILL never leaves a stale lock); a second writer
//     is refused at once, naming the first one's PID (kept in DIR/.vkvio.lock while it writes);
//   - outputs are staged under hidden temporary names (`.NAME.tmp`, or a whole tree in
//     `.vkvio-staging.tmp/`) and renamed into place only when complete, so a full disk, an error
//     or a kill never leaves a half-written file under a final name; what was staged and not
//     committed is removed when the OutputFolder is destroyed;
//   - temporaries left by a writer that was killed are stale once the lock is ours: they are
//     removed, and each is reported by its hidden path (ls does not show them).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace vkvio::io {

/// Where `path` is staged: `.NAME.tmp` in the same folder (a rename within one file system is atomic).
[[nodiscard]] std::filesystem::path temporary_path_of(const std::filesystem::path& path);

class OutputFolder {
 public:
  /// Creates `dir` (and its parents) and locks it for `command` (named in the lock file, e.g.
  /// "vkvio run"). Throws vkvio::Error naming the folder: a path that is a file, a folder that
  /// cannot be created, another process writing into it (with its PID).
  OutputFolder(std::filesystem::path dir, std::string command);
  ~OutputFolder();
  OutputFolder(OutputFolder&& other) noexcept;
  OutputFolder& operator=(OutputFolder&&) = delete;
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }

  /// Removes the temporaries of `names` (`.NAME.tmp`, files or folders) and the staging tree left
  /// by a writer that was killed; returns their paths for the caller to report.
  std::vector<std::filesystem::path> remove_stale_temporaries(const std::vector<std::string>& names);

  /// Throws naming the folder when no file can be created in it (checked before any work).
  void check_writable() const;

  /// The temporary path to write DIR/`name` to (a file, or with `folder` an empty folder);
  /// `name` may hold subfolders ("data/a.csv"), created here.
  std::filesystem::path stage(const std::string& name, bool folder = false);

  /// A hidden staging folder to write a whole tree into as if it were DIR; commit() moves each of
  /// its top-level entries into DIR (an entry of the same name is replaced).
  std::filesystem::path stage_tree();

  /// Renames everything staged into place: the files of stage() in the order they were staged,
  /// then the tree's entries, those named in `last` last in that order (e.g. a summary that says
  /// the rest is complete). Throws naming the path that could not be renamed.
  void commit(const std::vector<std::string>& last = {});

  /// Removes what was staged and not committed (also done by the destructor).
  void discard() noexcept;

  /// Notes for the user that are not errors (the lock could not be taken on this file system).
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }
  void add_warning(std::string line) { warnings_.push_back(std::move(line)); }

 private:
  void lock(const std::string& command);

  std::filesystem::path dir_;
  int dir_fd_ = -1;
  bool wrote_lock_file_ = false;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  ///< (temporary, final)
  std::filesystem::path tree_;
  std::vector<std::string> warnings_;
};

}  // namespace vkvio::io
