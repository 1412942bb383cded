// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/checked_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

constexpr std::size_t kBufferBytes = 1 << 16;

/// How a file is named in errors: a staged temporary (`.NAME.tmp`, output_folder.hpp) by the
/// name it was to get, which is what the user asked for, with the temporary beside it.
std::string display_name(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const std::string suffix = ".tmp";
  if (name.size() > 1 + suffix.size() && name.front() == '.' && name.ends_with(suffix)) {
    return fmt::format("{} (staged as {})",
                       (path.parent_path() / name.substr(1, name.size() - 1 - suffix.size())).string(), name);
  }
  return path.string();
}

}  // namespace

std::string write_error_reason(int error_number) {
  switch (error_number) {
    case ENOSPC: return fmt::format("{} (the disk is full)", std::strerror(error_number));
    case EDQUOT: return fmt::format("{} (the disk quota is used up)", std::strerror(error_number));
    case EFBIG: return fmt::format("{} (over the file-size limit, `ulimit -f`)", std::strerror(error_number));
    default: return std::strerror(error_number);
  }
}

CheckedFile::CheckedFile(std::filesystem::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw make_error("{}: cannot open for writing: {}", display_name(path_), write_error_reason(errno));
  buffer_.reserve(kBufferBytes);
}

CheckedFile::~CheckedFile() {
  if (fd_ >= 0) ::close(fd_);
}

CheckedFile::CheckedFile(CheckedFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)), buffer_(std::move(other.buffer_)) {}

void CheckedFile::write(std::string_view bytes) {
  if (fd_ < 0) throw make_error("{}: written after it was closed", path_.string());
  if (buffer_.size() + bytes.size() > kBufferBytes) flush_buffer();
  if (bytes.size() >= kBufferBytes) {
    buffer_.assign(bytes);
    flush_buffer();
    return;
  }
  buffer_.append(bytes);
}

void CheckedFile::flush_buffer() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // write(2) returns a short count first and the error on the next call; either way the
      // bytes did not all arrive.
      const int error_number = n < 0 ? errno : ENOSPC;
      throw make_error("{}: write failed after {} bytes: {}", display_name(path_),
                       static_cast<long long>(::lseek(fd_, 0, SEEK_CUR)), write_error_reason(error_number));
    }
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void CheckedFile::close() {
  if (fd_ < 0) return;
  flush_buffer();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throw make_error("{}: closing failed: {}", display_name(path_), write_error_reason(errno));
}

void write_file_checked(const std::filesystem::path& path, std::string_view text) {
  CheckedFile file(path);
  file.write(text);
  file.close();
}

}  // namespace vkvio::io
