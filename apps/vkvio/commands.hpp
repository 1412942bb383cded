// SPDX-License-Identifier: BSD-3-Clause
// Each subcommand lives in its own cmd_<name>.cpp and registers itself on the app here.
#pragma once

#include <CLI/CLI.hpp>

namespace vkvio::app {

void register_info_command(CLI::App& app);
void register_track_command(CLI::App& app);
void register_eval_command(CLI::App& app);
void register_report_command(CLI::App& app);
void register_table_command(CLI::App& app);
void register_bench_command(CLI::App& app);
void register_devices_command(CLI::App& app);
void register_run_command(CLI::App& app);
void register_calib_command(CLI::App& app);
void register_simulate_command(CLI::App& app);

}  // namespace vkvio::app
