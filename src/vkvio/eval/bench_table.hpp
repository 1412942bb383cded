// SPDX-License-Identifier: BSD-3-Clause
// The paper's runtime table (Table III columns: FPS, FE, BE, E2E with speedups, p99, ATE, RTE)
// built from run summaries; used by `vkvio bench` and `vkvio table`.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vkvio/eval/run_files.hpp"

namespace vkvio::eval {

struct BenchRow {
  RunSummary run;
  std::optional<double> fe_speedup;   ///< mean FE of the CPU run of the same dataset / this run's
  std::optional<double> e2e_speedup;  ///< the same for E2E
};

/// Rows in the given order, with speedups against the CPU-frontend run of the same dataset and
/// preset (else the same dataset's default-preset CPU run); none for a CPU baseline itself.
[[nodiscard]] std::vector<BenchRow> make_bench_rows(const std::vector<RunSummary>& runs);

enum class TableStyle { Text, Markdown };

/// One line per run: sequence, frontend, preset, FPS, FE mean ± std, FE speedup, BE, E2E, E2E
/// speedup, p99 of E2E, ATE, RTE (ms and m).
[[nodiscard]] std::string format_bench_table(const std::vector<BenchRow>& rows, TableStyle style = TableStyle::Text);

/// {"rows": [summary.json object + "fe_speedup", "e2e_speedup"]} (docs/file_formats.md).
[[nodiscard]] nlohmann::json bench_json(const std::vector<BenchRow>& rows);

/// Writes DIR/bench.json and DIR/table.txt (creating DIR).
void write_bench_outputs(const std::filesystem::path& dir, const std::vector<BenchRow>& rows);

}  // namespace vkvio::eval
