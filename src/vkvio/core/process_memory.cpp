// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/core/process_memory.hpp"

#include <unistd.h>

#include <fstream>

namespace vkvio {

std::optional<std::size_t> resident_set_bytes() {
  // statm: total and resident size in pages; one small read, cheap enough to sample every second.
  std::ifstream statm("/proc/self/statm");
  std::size_t total_pages = 0;
  std::size_t resident_pages = 0;
  if (!(statm >> total_pages >> resident_pages)) return std::nullopt;
  const long page_bytes = ::sysconf(_SC_PAGESIZE);
  if (page_bytes <= 0) return std::nullopt;
  return resident_pages * static_cast<std::size_t>(page_bytes);
}

}  // namespace vkvio
