// SPDX-License-Identifier: BSD-3-Clause
// Writing a file so that every failure is seen: std::ofstream loses the error of the bytes still in
// its buffer when it is destroyed (a full disk, a file-size limit), and a caller that checked the
// stream after `<<` then exits 0 with the file cut mid-line. Here every write(2) and the close(2)
// are checked, and an error names the file and the reason (ENOSPC, EFBIG, ...).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace vkvio::io {

/// A file opened for writing (created or truncated). Buffered; `close()` must be called for the
/// bytes to count as written: the destructor of an unclosed file only releases it (an error path).
class CheckedFile {
 public:
  explicit CheckedFile(std::filesystem::path path);
  ~CheckedFile();
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;
  CheckedFile(CheckedFile&& other) noexcept;
  CheckedFile& operator=(CheckedFile&&) = delete;

  /// Appends `bytes`; throws vkvio::Error naming the file when the system refuses them.
  void write(std::string_view bytes);
  /// Writes what is buffered and closes the file; throws naming the file on any failure.
  void close();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  void flush_buffer();

  std::filesystem::path path_;
  int fd_ = -1;
  std::string buffer_;
};

/// Writes `text` as the whole content of `path` (created or truncated), every step checked.
void write_file_checked(const std::filesystem::path& path, std::string_view text);

/// The one-line reason for a failed write, with what a user can do about the usual ones.
[[nodiscard]] std::string write_error_reason(int error_number);

}  // namespace vkvio::io
