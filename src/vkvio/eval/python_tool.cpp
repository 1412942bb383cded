// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/python_tool.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "vkvio/core/error.hpp"
#include "vkvio/core/install_paths.hpp"

extern char** environ;

#ifndef VKVIO_REPO_TOOLS_DIR
#error "VKVIO_REPO_TOOLS_DIR must be defined by src/vkvio/eval/module.cmake"
#endif
#ifndef VKVIO_PYTHON3
#define VKVIO_PYTHON3 "python3"
#endif

namespace vkvio::eval {

std::filesystem::path tools_dir() {
  if (const char* env = std::getenv("VKVIO_TOOLS_DIR"); env != nullptr && *env != '\0') {
    if (!std::filesystem::is_directory(env)) throw make_error("VKVIO_TOOLS_DIR={} is not a folder", env);
    return env;
  }
  if (const auto installed = installed_share_dir("tools")) return *installed;  // an installed app
  const std::filesystem::path compiled = VKVIO_REPO_TOOLS_DIR;
  if (std::filesystem::is_directory(compiled)) return compiled;
  throw make_error(
      "the tools folder {} (from the build) is gone; set VKVIO_TOOLS_DIR to the folder holding "
      "plot_report.py",
      compiled.string());
}

std::string python_interpreter() {
  if (const char* env = std::getenv("VKVIO_PYTHON"); env != nullptr && *env != '\0') return env;
  return VKVIO_PYTHON3;
}

int run_python_tool(const std::string& script, const std::vector<std::string>& args) {
  const std::filesystem::path script_path = tools_dir() / script;
  if (!std::filesystem::is_regular_file(script_path)) {
    throw make_error("{}: tool script not found (set VKVIO_TOOLS_DIR to the repository's tools/)",
                     script_path.string());
  }
  std::vector<std::string> argv_strings{python_interpreter(), script_path.string()};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    throw make_error("cannot start '{}': {} (set VKVIO_PYTHON to a python3 with numpy and matplotlib)", argv_strings[0],
                     std::strerror(rc));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw make_error("waitpid for '{}' failed: {}", argv_strings[0], std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace vkvio::eval
