// SPDX-License-Identifier: BSD-3-Clause
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "commands.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"VkVIO: visual-inertial odometry with a Vulkan compute frontend"};
  app.set_version_flag("--version", std::string(vkvio::version()));
  app.require_subcommand(1);
  vkvio::app::register_info_command(app);
  vkvio::app::register_track_command(app);
  vkvio::app::register_eval_command(app);
  vkvio::app::register_report_command(app);
  vkvio::app::register_table_command(app);
  vkvio::app::register_bench_command(app);
  vkvio::app::register_devices_command(app);
  vkvio::app::register_run_command(app);
  vkvio::app::register_calib_command(app);
  vkvio::app::register_convert_command(app);
  vkvio::app::register_simulate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const vkvio::app::ExitStatus& status) {
    return status.code;
  } catch (const vkvio::Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
