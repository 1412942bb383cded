// SPDX-License-Identifier: BSD-3-Clause
// Each subcommand lives in its own cmd_<name>.cpp and registers itself on the app here.
#pragma once

#include <CLI/CLI.hpp>

namespace vkvio::app {

/// Thrown by a command that has done its work and already said why it ends with this exit
/// status (an interrupted run: 130/143; a run whose health failed): main() returns it.
struct ExitStatus {
  int code = 1;
};

void register_info_command(CLI::App& app);
void register_track_command(CLI::App& app);
void register_eval_command(CLI::App& app);
void register_report_command(CLI::App& app);
void register_table_command(CLI::App& app);
void register_bench_command(CLI::App& app);
void register_devices_command(CLI::App& app);
void register_run_command(CLI::App& app);
void register_calib_command(CLI::App& app);
void register_convert_command(CLI::App& app);
void register_simulate_command(CLI::App& app);
void register_view_command(CLI::App& app);

}  // namespace vkvio::app
