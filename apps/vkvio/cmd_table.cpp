// SPDX-License-Identifier: BSD-3-Clause
// `vkvio table RUN_DIR...`: the paper's runtime table (Table III columns) from finished runs, rows
// ordered by pixels per frame, and the per-camera counts of each run.
#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "run_tables.hpp"
#include "vkvio/eval/bench_table.hpp"
#include "vkvio/eval/run_files.hpp"

namespace vkvio::app {
namespace {

struct TableArgs {
  std::vector<std::string> run_dirs;
  std::string out;
  bool markdown = false;
};

void run_table(const TableArgs& args) {
  std::vector<eval::RunSummary> runs;
  for (const std::string& dir : args.run_dirs)
    runs.push_back(eval::read_run_summary(std::filesystem::path(dir) / "summary.json"));
  sort_by_pixels_per_frame(runs);
  const auto rows = eval::make_bench_rows(runs);
  fmt::print("{}", eval::format_bench_table(rows, args.markdown ? eval::TableStyle::Markdown : eval::TableStyle::Text));
  const std::string cameras = format_camera_table(runs);
  fmt::print("{}", cameras);
  if (!args.out.empty()) {
    eval::write_bench_outputs(args.out, rows);
    write_text_file(std::filesystem::path(args.out) / "cameras.txt", cameras);
  }
}

}  // namespace

void register_table_command(CLI::App& app) {
  auto args = std::make_shared<TableArgs>();
  auto* cmd = app.add_subcommand("table", "Print FPS, FE/BE/E2E (with speedups vs CPU), p99, ATE, RTE of run folders");
  cmd->add_option("RUN_DIR", args->run_dirs, "folders written by `vkvio run` (their summary.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "also write bench.json and table.txt to this folder");
  cmd->add_flag("--markdown", args->markdown, "print a Markdown table (for BENCHMARKS.md)");
  cmd->callback([args] { run_table(*args); });
}

}  // namespace vkvio::app
