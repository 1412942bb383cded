// SPDX-License-Identifier: BSD-3-Clause
// One fuzz target per parser. A target file defines its body with VKVIO_FUZZ_TARGET(name); the
// same file becomes a libFuzzer executable (built by clang from fuzz/CMakeLists.txt as its own
// project, VKVIO_FUZZ_LIBFUZZER defined) or registers itself with the replay harness that the
// regular g++ test suite runs over fuzz/corpus/<name>/ (vkvio_fuzz_replay_tests).
//
// The contract every target checks: a parser given any bytes either succeeds or throws
// vkvio::Error whose message is one non-empty line. Any other exception, a crash, a sanitizer
// report or a hang is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkvio::fuzz {

using TargetFunction = void (*)(std::span<const uint8_t> data);

struct Target {
  std::string name;  ///< also the corpus folder's name
  TargetFunction run = nullptr;
};

/// Every target linked into this executable, in registration order.
std::vector<Target>& registered_targets();

struct Registrar {
  Registrar(const char* name, TargetFunction run);
};

/// Thrown when a parser breaks the contract without crashing (e.g. a multi-line or empty error
/// message, or a file it wrote that it cannot read back). Never caught by the targets.
class ContractViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Runs `parse`; a vkvio::Error with a one-line message is the expected way to reject input and
/// is swallowed. Everything else propagates.
void expect_clean_errors(const std::function<void()>& parse);

/// A folder private to this process and target (`<TMPDIR>/vkvio_fuzz_<pid>/<name>`), created on
/// first use and removed when the process exits normally.
std::filesystem::path scratch_dir(std::string_view name);

void write_bytes(const std::filesystem::path& path, std::span<const uint8_t> data);
void write_text(const std::filesystem::path& path, std::string_view text);

/// The input without its first byte, and that byte modulo `choices` (0 for an empty input): lets
/// one target feed several files or formats, the corpus seeds starting with '0', '1', ...
struct Selected {
  std::size_t choice = 0;
  std::span<const uint8_t> rest;
};
Selected select(std::span<const uint8_t> data, std::size_t choices);

}  // namespace vkvio::fuzz

#if defined(VKVIO_FUZZ_LIBFUZZER)
#define VKVIO_FUZZ_TARGET(name)                                             \
  static void vkvio_fuzz_##name(std::span<const uint8_t> data);             \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    vkvio_fuzz_##name(std::span<const uint8_t>(data, size));                \
    return 0;                                                               \
  }                                                                         \
  static void vkvio_fuzz_##name(std::span<const uint8_t> data)
#else
#define VKVIO_FUZZ_TARGET(name)                                                                \
  static void vkvio_fuzz_##name(std::span<const uint8_t> data);                                \
  static const ::vkvio::fuzz::Registrar vkvio_fuzz_registrar_##name(#name, vkvio_fuzz_##name); \
  static void vkvio_fuzz_##name(std::span<const uint8_t> data)
#endif
