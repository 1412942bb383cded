// SPDX-License-Identifier: BSD-3-Clause
// `vkvio report RUN_DIR...`: the paper's figures and table for a set of runs (tools/plot_report.py).
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/eval/python_tool.hpp"
#include "vkvio/io/output_folder.hpp"

namespace vkvio::app {
namespace {

struct ReportArgs {
  std::vector<std::string> run_dirs;
  std::string out = "report";
};

void run_report(const ReportArgs& args) {
  for (const std::string& dir : args.run_dirs) {
    // Checked here so the message is ours, not a Python traceback.
    if (!std::filesystem::is_regular_file(std::filesystem::path(dir) / "summary.json")) {
      throw make_error("{}: not a run directory (no summary.json; write one with `vkvio run --out`)", dir);
    }
  }
  // The script writes into a staging folder moved into place when it succeeded: a failure (a full
  // disk, a plot error) leaves no half report, and the folder is locked while it runs.
  io::OutputFolder out(args.out, "vkvio report");
  out.remove_stale_temporaries({});
  out.check_writable();
  const std::filesystem::path staging = out.stage_tree();
  std::vector<std::string> script_args{"--out", staging.string()};
  script_args.insert(script_args.end(), args.run_dirs.begin(), args.run_dirs.end());
  const int status = eval::run_python_tool("plot_report.py", script_args);
  if (status != 0) throw make_error("tools/plot_report.py failed with exit status {} (see its message above)", status);
  out.commit({"report.html"});  // the page last: the figures it shows are in place
  fmt::print("report written to {}\n", (std::filesystem::path(args.out) / "report.html").string());
}

}  // namespace

void register_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand("report", "Plots and an HTML table (paper Table III, Figs. 6, 7, 9) for run folders");
  cmd->add_option("RUN_DIR", args->run_dirs,
                  "folders written by `vkvio run` (summary.json, frames.csv, trajectory.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "output folder for the PNGs and report.html")->capture_default_str();
  cmd->callback([args] { run_report(*args); });
}

}  // namespace vkvio::app
