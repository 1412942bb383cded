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
  app.footer(
      "Exit status: 0 done; 1 an error (one line naming the file and field, or the option and its range); 2 run "
      "finished without vision for too long (--allow-degraded accepts it); 128+N stopped by signal N (129 SIGHUP, 130 "
      "SIGINT, 143 SIGTERM) after writing what there is, marked interrupted; 100-114 the command line did not parse "
      "(104 a value of the wrong type, 105 a value outside its allowed set or range, or a missing path, 106 a required "
      "option or argument missing, 109 an argument the command does not take). README.md has the details.");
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
  vkvio::app::register_view_command(app);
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
