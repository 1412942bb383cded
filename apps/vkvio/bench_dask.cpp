// SPDX-License-Identifier: BSD-3-Clause
#include "bench_dask.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "vkvio/core/error.hpp"
#include "vkvio/eval/python_tool.hpp"

namespace vkvio::app {
namespace {

namespace fs = std::filesystem;

/// The folder holding the vkvio package that belongs to this program, or empty: build/python for
/// build/apps/vkvio, SITE for SITE/vkvio/bin/vkvio (a pip-installed package).
fs::path package_parent_of(const fs::path& exe) {
  const fs::path dir = exe.parent_path();
  for (const fs::path& candidate : {dir.parent_path() / "python", dir.parent_path().parent_path()}) {
    std::error_code ec;
    if (fs::is_regular_file(candidate / "vkvio" / "batch.py", ec)) return candidate;
  }
  return {};
}

}  // namespace

void exec_bench_on_dask(const std::vector<std::string>& batch_args) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    ::setenv("VKVIO_APP", exe.c_str(), 1);
    if (const fs::path parent = package_parent_of(exe); !parent.empty()) {
      const char* old = std::getenv("PYTHONPATH");
      const std::string path = old != nullptr && *old != '\0' ? parent.string() + ":" + old : parent.string();
      ::setenv("PYTHONPATH", path.c_str(), 1);
    }
  }
  std::vector<std::string> argv_strings{eval::python_interpreter(), "-m", "vkvio.batch"};
  argv_strings.insert(argv_strings.end(), batch_args.begin(), batch_args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  ::execvp(argv[0], argv.data());
  throw make_error(
      "--dask: cannot start '{}': {} (set VKVIO_PYTHON to a python3 with the vkvio package and Dask "
      "distributed)",
      argv_strings[0], std::strerror(errno));
}

}  // namespace vkvio::app
