// SPDX-License-Identifier: BSD-3-Clause
// The files of a run directory written by `vkvio run` and read by `vkvio report`/`vkvio bench`:
// frames.csv (per-frame timing) and summary.json. Layouts: docs/file_formats.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vkvio/eval/timing_stats.hpp"

namespace vkvio::eval {

/// One processed frame. Times are milliseconds; a stage that did not run is NaN (written empty).
/// frontend_ms, backend_ms and e2e_ms are host wall-clock intervals (the paper's FE, BE, E2E);
/// the stage times are the frontend's own per-stage times (host for the CPU frontend, GPU
/// timestamps for the Vulkan one).
struct FrameRecord {
  int64_t t_ns = 0;
  double pyramid_ms = 0.0;
  double tracking_ms = 0.0;
  double detection_ms = 0.0;
  double matching_ms = 0.0;
  double frontend_ms = 0.0;
  double backend_ms = 0.0;
  double e2e_ms = 0.0;
  int64_t tracked_points = 0;
  int64_t landmarks = 0;
  bool keyframe = false;
  /// The frame's health (odometry::frame_health_name: ok, degraded, lost, ...); empty in files
  /// written before the column existed.
  std::string state;
};

/// The header line of frames.csv, without a trailing newline.
[[nodiscard]] const std::string& frames_csv_header();
void write_frames_csv(const std::filesystem::path& path, const std::vector<FrameRecord>& frames);
/// Reads frames.csv (also the older layout without the `state` column); throws vkvio::Error "<file>:<line>: ..." naming
/// the column on bad input.
[[nodiscard]] std::vector<FrameRecord> read_frames_csv(const std::filesystem::path& path);

/// Per-frame timing summarised the paper's way.
struct RunTiming {
  std::size_t frames = 0;
  double wall_time_s = 0.0;  ///< whole run, first frame in to last pose out
  double fps = 0.0;          ///< frames / wall_time_s
  TimingStats frontend_ms, backend_ms, e2e_ms;
  TimingStats pyramid_ms, tracking_ms, detection_ms, matching_ms;
};

[[nodiscard]] RunTiming summarize_timing(const std::vector<FrameRecord>& frames, double wall_time_s);

/// summary.json of one run.
struct RunSummary {
  std::string dataset;             ///< short sequence name, e.g. "V1_01" (the table's row key)
  std::string frontend;            ///< "cpu" or "vulkan"
  std::string preset = "default";  ///< "default" or "lite"
  std::string device;              ///< CPU model or GPU name
  int64_t pixels_per_frame = 0;    ///< sum over cameras of width × height (Fig. 6 ordering)
  RunTiming timing;
  std::optional<double> ate_rmse_m;  ///< absent without ground truth
  std::optional<double> rte_rmse_m;
  nlohmann::json accuracy;  ///< the full `vkvio eval --json` object, or null
  nlohmann::json extra;     ///< anything else the writer wants to keep (config, versions), or null
};

[[nodiscard]] nlohmann::json to_json(const RunSummary& summary);
/// `where` names the file for errors.
[[nodiscard]] RunSummary run_summary_from_json(const nlohmann::json& j, const std::string& where);
void write_run_summary(const std::filesystem::path& path, const RunSummary& summary);
[[nodiscard]] RunSummary read_run_summary(const std::filesystem::path& path);

}  // namespace vkvio::eval
