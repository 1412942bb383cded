// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/python_tool.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

TEST(PythonTool, FindsTheRepositoryToolsFolder) {
  ::unsetenv("VKVIO_TOOLS_DIR");
  EXPECT_TRUE(std::filesystem::is_regular_file(tools_dir() / "plot_report.py"));
  EXPECT_TRUE(std::filesystem::is_regular_file(tools_dir() / "eval_check.py"));
}

TEST(PythonTool, EnvironmentOverridesAreChecked) {
  ::setenv("VKVIO_TOOLS_DIR", "/nonexistent/vkvio/tools", 1);
  EXPECT_THROW((void)tools_dir(), Error);
  ::setenv("VKVIO_TOOLS_DIR", VKVIO_SOURCE_DIR "/tools", 1);
  EXPECT_EQ(tools_dir(), std::filesystem::path(VKVIO_SOURCE_DIR "/tools"));
  EXPECT_THROW((void)run_python_tool("no_such_script.py", {}), Error);
  ::unsetenv("VKVIO_TOOLS_DIR");

  ::setenv("VKVIO_PYTHON", "/nonexistent/python3", 1);
  EXPECT_EQ(python_interpreter(), "/nonexistent/python3");
  EXPECT_THROW((void)run_python_tool("eval_check.py", {"--help"}), Error);  // cannot start
  ::unsetenv("VKVIO_PYTHON");
}

}  // namespace
}  // namespace vkvio::eval
