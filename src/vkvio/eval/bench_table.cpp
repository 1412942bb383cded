// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/bench_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "vkvio/core/error.hpp"
#include "vkvio/io/checked_file.hpp"
#include "vkvio/io/output_folder.hpp"

namespace vkvio::eval {
namespace {

const RunSummary* find_cpu_baseline(const std::vector<RunSummary>& runs, const RunSummary& run) {
  const RunSummary* fallback = nullptr;
  for (const RunSummary& b : runs) {
    if (b.dataset != run.dataset || b.frontend != "cpu") continue;
    if (b.preset == run.preset) return &b;
    if (b.preset == "default" && fallback == nullptr) fallback = &b;
  }
  return fallback;
}

std::optional<double> ratio(const TimingStats& baseline, const TimingStats& run) {
  if (baseline.count == 0 || run.count == 0 || run.mean <= 0.0) return std::nullopt;
  return baseline.mean / run.mean;
}

std::string mean_std(const TimingStats& s) {
  return s.count == 0 ? "-" : fmt::format("{:.2f} ± {:.2f}", s.mean, s.std);
}
std::string speedup(const std::optional<double>& x) { return x ? fmt::format("{:.1f}x", *x) : "-"; }
/// To 0.1 mm: short runs differ below a millimetre.
std::string metres(const std::optional<double>& x) { return x ? fmt::format("{:.4f}", *x) : "-"; }

/// Display width in columns: "±" is one column but two UTF-8 bytes.
std::size_t display_width(const std::string& s) {
  std::size_t w = 0;
  for (const unsigned char c : s) w += (c & 0xC0) != 0x80 ? 1 : 0;
  return w;
}

}  // namespace

std::vector<BenchRow> make_bench_rows(const std::vector<RunSummary>& runs) {
  std::vector<BenchRow> rows;
  for (const RunSummary& run : runs) {
    BenchRow row{run, std::nullopt, std::nullopt};
    const RunSummary* base = find_cpu_baseline(runs, run);
    if (base != nullptr && base != &run) {
      row.fe_speedup = ratio(base->timing.frontend_ms, run.timing.frontend_ms);
      row.e2e_speedup = ratio(base->timing.e2e_ms, run.timing.e2e_ms);
    }
    rows.push_back(row);
  }
  return rows;
}

std::string format_bench_table(const std::vector<BenchRow>& rows, TableStyle style) {
  const std::vector<std::string> header{"Seq.",    "Frontend", "Preset",   "FPS",      "FE [ms]", "FE spd.",
                                        "BE [ms]", "E2E [ms]", "E2E spd.", "p99 [ms]", "ATE [m]", "RTE [m]"};
  std::vector<std::vector<std::string>> cells{header};
  for (const BenchRow& r : rows) {
    const RunTiming& t = r.run.timing;
    cells.push_back({r.run.dataset, r.run.frontend, r.run.preset, fmt::format("{:.0f}", t.fps), mean_std(t.frontend_ms),
                     speedup(r.fe_speedup), mean_std(t.backend_ms), mean_std(t.e2e_ms), speedup(r.e2e_speedup),
                     t.e2e_ms.count == 0 ? "-" : fmt::format("{:.2f}", t.e2e_ms.p99), metres(r.run.ate_rmse_m),
                     metres(r.run.rte_rmse_m)});
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c) width[c] = std::max(width[c], display_width(line[c]));
  }
  std::string out;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on chains of string operator+.
  const auto append_padded = [&](const std::string& s, std::size_t c) {
    const std::size_t fill = width[c] - display_width(s);
    if (c >= 3) out.append(fill, ' ');  // numbers right-aligned
    out.append(s);
    if (c < 3) out.append(fill, ' ');  // names left-aligned
  };
  for (std::size_t l = 0; l < cells.size(); ++l) {
    const auto& line = cells[l];
    for (std::size_t c = 0; c < line.size(); ++c) {
      if (style == TableStyle::Markdown) {
        out.append("| ");
        append_padded(line[c], c);
        out.append(" ");
      } else {
        if (c != 0) out.append("  ");
        append_padded(line[c], c);
      }
    }
    out.append(style == TableStyle::Markdown ? "|\n" : "\n");
    if (l == 0 && style == TableStyle::Markdown) {
      for (std::size_t c = 0; c < line.size(); ++c) {
        out.append("|");
        out.append(c < 3 ? width[c] + 2 : width[c] + 1, '-');
        if (c >= 3) out.append(":");
      }
      out.append("|\n");
    }
  }
  return out;
}

nlohmann::json bench_json(const std::vector<BenchRow>& rows) {
  nlohmann::json list = nlohmann::json::array();
  for (const BenchRow& r : rows) {
    nlohmann::json j = to_json(r.run);
    j["fe_speedup"] = r.fe_speedup ? nlohmann::json(*r.fe_speedup) : nlohmann::json(nullptr);
    j["e2e_speedup"] = r.e2e_speedup ? nlohmann::json(*r.e2e_speedup) : nlohmann::json(nullptr);
    list.push_back(std::move(j));
  }
  return {{"rows", list}};
}

void write_bench_outputs(const std::filesystem::path& dir, const std::vector<BenchRow>& rows) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw make_error("{}: cannot create folder: {}", dir.string(), ec.message());
  // Through temporaries: a bench stopped or failing here leaves no file cut short.
  for (const auto& [name, text] :
       {std::pair{"bench.json", bench_json(rows).dump(2) + '\n'}, std::pair{"table.txt", format_bench_table(rows)}}) {
    const std::filesystem::path temporary = io::temporary_path_of(dir / name);
    try {
      io::write_file_checked(temporary, text);
      std::filesystem::rename(temporary, dir / name);
    } catch (...) {
      std::filesystem::remove(temporary, ec);
      throw;
    }
  }
}

}  // namespace vkvio::eval
