// SPDX-License-Identifier: BSD-3-Clause
// For tests: a full disk without privileges. A file-size limit (RLIMIT_FSIZE) on this process
// while the object lives, with SIGXFSZ ignored so that a write(2) past it fails with EFBIG instead
// of killing the process, as a write to a full disk fails with ENOSPC.
#pragma once

#include <sys/resource.h>

#include <csignal>

namespace vkvio::io {

class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &previous_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = previous_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previous_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit previous_{};
  void (*previous_handler_)(int) = SIG_DFL;
};

}  // namespace vkvio::io
