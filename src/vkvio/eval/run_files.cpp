// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/run_files.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "vkvio/core/error.hpp"
#include "vkvio/core/text_lines.hpp"
#include "vkvio/io/checked_file.hpp"

namespace vkvio::eval {
namespace {

constexpr std::size_t kFrameColumns = 12;
constexpr std::size_t kFrameColumnsBeforeState = 11;  ///< files written before the `state` column

std::string format_ms(double ms) { return std::isfinite(ms) ? fmt::format("{:.6f}", ms) : std::string(); }

template <typename T>
T parse_cell(const std::filesystem::path& path, std::size_t line_number, std::string_view cell, std::size_t column) {
  T value{};
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (ec != std::errc() || ptr != cell.data() + cell.size()) {
    const std::string header = frames_csv_header();
    const auto names = split_commas(header);
    throw make_error("{}:{}: column '{}' = '{}' is not a number", path.string(), line_number, names[column], cell);
  }
  return value;
}

double parse_ms(const std::filesystem::path& path, std::size_t line_number, std::string_view cell, std::size_t column) {
  if (cell.empty() || cell == "nan" || cell == "NaN") return std::numeric_limits<double>::quiet_NaN();
  return parse_cell<double>(path, line_number, cell, column);
}

std::optional<double> optional_number(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  if (!j[key].is_number()) throw make_error("{}: '{}' must be a number, found {}", where, key, j[key].dump());
  return j[key].get<double>();
}

/// A count: a whole number from 0 to 2^53 (what a double holds exactly; a cast of anything
/// outside the integer type's range is undefined).
std::optional<double> optional_count(const nlohmann::json& j, const char* key, const std::string& where) {
  const std::optional<double> value = optional_number(j, key, where);
  if (value && !(*value >= 0.0 && *value <= 9007199254740992.0 && *value == std::floor(*value))) {
    throw make_error("{}: '{}' must be a whole number >= 0, found {}", where, key, j[key].dump());
  }
  return value;
}

std::string required_string(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string()) throw make_error("{}: '{}' must be a string", where, key);
  return j[key].get<std::string>();
}

}  // namespace

const std::string& frames_csv_header() {
  static const std::string header =
      "t_ns,pyramid_ms,tracking_ms,detection_ms,matching_ms,frontend_ms,backend_ms,e2e_ms,tracked_points,landmarks,"
      "keyframe,state";
  return header;
}

void write_frames_csv(const std::filesystem::path& path, const std::vector<FrameRecord>& frames) {
  io::CheckedFile out(path);  // every write checked: a full disk is an error naming the file
  out.write(frames_csv_header() + '\n');
  for (const FrameRecord& f : frames) {
    out.write(fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", f.t_ns, format_ms(f.pyramid_ms),
                          format_ms(f.tracking_ms), format_ms(f.detection_ms), format_ms(f.matching_ms),
                          format_ms(f.frontend_ms), format_ms(f.backend_ms), format_ms(f.e2e_ms), f.tracked_points,
                          f.landmarks, f.keyframe ? 1 : 0, f.state));
  }
  out.close();
}

std::vector<FrameRecord> read_frames_csv(const std::filesystem::path& path) {
  std::vector<FrameRecord> frames;
  for (const NumberedLine& content : read_content_lines(path, "frames file")) {
    const std::string_view t = content.text;
    const std::size_t number = content.number;
    if (t.substr(0, 4) == "t_ns") continue;  // the header
    const auto cells = split_commas(t);
    if (cells.size() != kFrameColumns && cells.size() != kFrameColumnsBeforeState) {
      throw make_error("{}:{}: {} columns, expected {} ({})", path.string(), number, cells.size(), kFrameColumns,
                       frames_csv_header());
    }
    FrameRecord f;
    f.t_ns = parse_cell<int64_t>(path, number, cells[0], 0);
    f.pyramid_ms = parse_ms(path, number, cells[1], 1);
    f.tracking_ms = parse_ms(path, number, cells[2], 2);
    f.detection_ms = parse_ms(path, number, cells[3], 3);
    f.matching_ms = parse_ms(path, number, cells[4], 4);
    f.frontend_ms = parse_ms(path, number, cells[5], 5);
    f.backend_ms = parse_ms(path, number, cells[6], 6);
    f.e2e_ms = parse_ms(path, number, cells[7], 7);
    f.tracked_points = parse_cell<int64_t>(path, number, cells[8], 8);
    f.landmarks = parse_cell<int64_t>(path, number, cells[9], 9);
    f.keyframe = parse_cell<int>(path, number, cells[10], 10) != 0;
    if (cells.size() > kFrameColumnsBeforeState) f.state = std::string(cells[11]);
    frames.push_back(f);
  }
  return frames;
}

RunTiming summarize_timing(const std::vector<FrameRecord>& frames, double wall_time_s) {
  RunTiming timing;
  timing.frames = frames.size();
  timing.wall_time_s = wall_time_s;
  timing.fps = wall_time_s > 0.0 ? static_cast<double>(frames.size()) / wall_time_s : 0.0;
  const auto stats_of = [&](double FrameRecord::*field) {
    std::vector<double> values;
    values.reserve(frames.size());
    for (const FrameRecord& f : frames) values.push_back(f.*field);
    return TimingStats::from(values);
  };
  timing.frontend_ms = stats_of(&FrameRecord::frontend_ms);
  timing.backend_ms = stats_of(&FrameRecord::backend_ms);
  timing.e2e_ms = stats_of(&FrameRecord::e2e_ms);
  timing.pyramid_ms = stats_of(&FrameRecord::pyramid_ms);
  timing.tracking_ms = stats_of(&FrameRecord::tracking_ms);
  timing.detection_ms = stats_of(&FrameRecord::detection_ms);
  timing.matching_ms = stats_of(&FrameRecord::matching_ms);
  return timing;
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json j;
  j["dataset"] = s.dataset;
  j["frontend"] = s.frontend;
  j["preset"] = s.preset;
  j["device"] = s.device;
  j["pixels_per_frame"] = s.pixels_per_frame;
  j["frames"] = s.timing.frames;
  j["wall_time_s"] = s.timing.wall_time_s;
  j["fps"] = s.timing.fps;
  j["ate_rmse_m"] = s.ate_rmse_m ? nlohmann::json(*s.ate_rmse_m) : nlohmann::json(nullptr);
  j["rte_rmse_m"] = s.rte_rmse_m ? nlohmann::json(*s.rte_rmse_m) : nlohmann::json(nullptr);
  j["timing_ms"] = {{"frontend", to_json(s.timing.frontend_ms)}, {"backend", to_json(s.timing.backend_ms)},
                    {"e2e", to_json(s.timing.e2e_ms)},           {"pyramid", to_json(s.timing.pyramid_ms)},
                    {"tracking", to_json(s.timing.tracking_ms)}, {"detection", to_json(s.timing.detection_ms)},
                    {"matching", to_json(s.timing.matching_ms)}};
  j["accuracy"] = s.accuracy;
  j["extra"] = s.extra;
  return j;
}

RunSummary run_summary_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw make_error("{}: expected a JSON object", where);
  RunSummary s;
  s.dataset = required_string(j, "dataset", where);
  s.frontend = required_string(j, "frontend", where);
  if (j.contains("preset") && j["preset"].is_string()) s.preset = j["preset"].get<std::string>();
  if (j.contains("device") && j["device"].is_string()) s.device = j["device"].get<std::string>();
  s.pixels_per_frame = static_cast<int64_t>(optional_count(j, "pixels_per_frame", where).value_or(0.0));
  s.timing.frames = static_cast<std::size_t>(optional_count(j, "frames", where).value_or(0.0));
  s.timing.wall_time_s = optional_number(j, "wall_time_s", where).value_or(0.0);
  s.timing.fps = optional_number(j, "fps", where).value_or(0.0);
  s.ate_rmse_m = optional_number(j, "ate_rmse_m", where);
  s.rte_rmse_m = optional_number(j, "rte_rmse_m", where);
  if (j.contains("timing_ms")) {
    const auto& t = j["timing_ms"];
    const auto stats = [&](const char* key) {
      return t.contains(key) ? timing_stats_from_json(t[key], fmt::format("{}: timing_ms.{}", where, key))
                             : TimingStats{};
    };
    s.timing.frontend_ms = stats("frontend");
    s.timing.backend_ms = stats("backend");
    s.timing.e2e_ms = stats("e2e");
    s.timing.pyramid_ms = stats("pyramid");
    s.timing.tracking_ms = stats("tracking");
    s.timing.detection_ms = stats("detection");
    s.timing.matching_ms = stats("matching");
  }
  if (j.contains("accuracy")) s.accuracy = j["accuracy"];
  if (j.contains("extra")) s.extra = j["extra"];
  return s;
}

void write_run_summary(const std::filesystem::path& path, const RunSummary& summary) {
  io::write_file_checked(path, to_json(summary).dump(2) + '\n');
}

RunSummary read_run_summary(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw make_error("{}: cannot open run summary", path.string());
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw make_error("{}: not valid JSON (byte {}): {}", path.string(), e.byte, e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range 406: a number beyond double's range
    throw make_error("{}: not valid JSON: {}", path.string(), e.what());
  }
  return run_summary_from_json(j, path.string());
}

}  // namespace vkvio::eval
