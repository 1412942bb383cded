// SPDX-License-Identifier: BSD-3-Clause
#include <unistd.h>

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <system_error>

#include "fuzz_target.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::fuzz {
namespace fs = std::filesystem;

namespace {

/// Removes the process's scratch folder at normal exit (a crash leaves it for inspection).
class ScratchRoot {
 public:
  ScratchRoot() : path_(base() / fmt::format("vkvio_fuzz_{}", ::getpid())) { fs::create_directories(path_); }
  ~ScratchRoot() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchRoot(const ScratchRoot&) = delete;
  ScratchRoot& operator=(const ScratchRoot&) = delete;
  const fs::path& path() const { return path_; }

 private:
  /// $VKVIO_FUZZ_SCRATCH, else /dev/shm (each input writes files: on a disk that costs more than
  /// the parsing), else the temp folder.
  static fs::path base() {
    if (const char* dir = std::getenv("VKVIO_FUZZ_SCRATCH"); dir != nullptr && *dir != '\0') return dir;
    std::error_code ec;
    if (fs::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0) return "/dev/shm";
    return fs::temp_directory_path();
  }

  fs::path path_;
};

}  // namespace

std::vector<Target>& registered_targets() {
  static std::vector<Target> targets;
  return targets;
}

Registrar::Registrar(const char* name, TargetFunction run) { registered_targets().push_back({name, run}); }

void expect_clean_errors(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const vkvio::Error& error) {
    const std::string_view message = error.what();
    if (message.empty()) throw ContractViolation("vkvio::Error with an empty message");
    if (message.find('\n') != std::string_view::npos) {
      throw ContractViolation(fmt::format("vkvio::Error message is not one line: {}", message));
    }
  }
}

fs::path scratch_dir(std::string_view name) {
  static const ScratchRoot root;
  const fs::path dir = root.path() / std::string(name);
  fs::create_directories(dir);
  return dir;
}

void write_bytes(const fs::path& path, std::span<const uint8_t> data) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (!out) throw ContractViolation(fmt::format("{}: cannot write the fuzz input", path.string()));
}

void write_text(const fs::path& path, std::string_view text) {
  write_bytes(path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Selected select(std::span<const uint8_t> data, std::size_t choices) {
  if (data.empty()) return {};
  return {data[0] % choices, data.subspan(1)};
}

}  // namespace vkvio::fuzz
