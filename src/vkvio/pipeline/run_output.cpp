// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/run_output.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/core/version.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/io/checked_file.hpp"
#include "vkvio/io/trajectory_io.hpp"
#include "vkvio/pipeline/frame_records.hpp"
#include "vkvio/pipeline/playback.hpp"

namespace vkvio::pipeline {
namespace {

namespace fs = std::filesystem;

/// Puts a comment line before the first pose of each new trajectory segment (an estimator reset):
/// readers skip '#' lines, so `vkvio eval` and other tools still read the file, and a person or
/// a script sees where the poses change their world frame. The file has one header line and
/// then one line per pose of `result.trajectory()`.
void mark_segments(const fs::path& path, const RunResult& result) {
  std::vector<std::pair<std::size_t, std::string>> marks;  // (pose index, comment)
  std::size_t pose_index = 0;
  int segment = -1;
  for (const odometry::FrameResult& r : result.frames) {
    if (!r.pose) continue;
    if (segment >= 0 && r.segment != segment) {
      marks.emplace_back(pose_index,
                         fmt::format("# segment {} from t_ns {}: the estimator was re-initialised; the poses "
                                     "from here on are in a new world frame",
                                     r.segment, r.t_ns));
    }
    segment = r.segment;
    ++pose_index;
  }
  if (marks.empty()) return;
  std::vector<std::string> lines;
  {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  std::string text;
  std::size_t next_mark = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    // Line 0 is the header, line k + 1 pose k.
    while (next_mark < marks.size() && i == marks[next_mark].first + 1) text += marks[next_mark++].second + "\n";
    text += lines[i] + "\n";
  }
  io::write_file_checked(path, text);
}

}  // namespace

const std::vector<std::string>& run_file_names() {
  static const std::vector<std::string> names{"trajectory.txt", "trajectory.csv", "frames.csv", "groundtruth.csv",
                                              "summary.json"};
  return names;
}

io::OutputFolder prepare_run_directory(const fs::path& dir, bool overwrite) {
  io::OutputFolder folder(dir, "vkvio run");  // locked first: two runs cannot both pass the check below
  // Under the lock, temporaries are what a killed writer left: never a run, removed (named by
  // their hidden paths, which ls does not show).
  for (const fs::path& stale : folder.remove_stale_temporaries(run_file_names())) {
    folder.add_warning(
        fmt::format("{}: removed a temporary left by a vkvio that was stopped while writing", stale.string()));
  }
  std::error_code ec;
  std::vector<std::string> found;
  for (const std::string& name : run_file_names()) {
    if (fs::exists(dir / name, ec)) found.push_back(name);
  }
  if (!found.empty() && !overwrite) {
    std::string list;
    for (const std::string& name : found) {
      if (!list.empty()) list.append(", ");
      list.append(name);
    }
    throw make_error(
        "{}: holds the files of another run ({}); this run would mix its files with them "
        "(--overwrite replaces them, or choose another output folder)",
        dir.string(), list);
  }
  for (const std::string& name : found) {
    fs::remove(dir / name, ec);
    if (ec) throw make_error("{}: cannot remove the old run's {}: {}", dir.string(), name, ec.message());
  }
  folder.check_writable();  // now, not after every frame was processed
  return folder;
}

std::string dataset_name_of(const fs::path& root) {
  fs::path p = fs::absolute(root).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.filename() == "mav0") p = p.parent_path();
  return p.filename().string();
}

nlohmann::json per_camera_counts(const std::vector<odometry::FrameResult>& results, std::size_t num_cameras) {
  std::vector<double> points(num_cameras, 0.0), observations(num_cameras, 0.0), hosted(num_cameras, 0.0);
  std::size_t tracked = 0, with_pose = 0;
  for (const odometry::FrameResult& r : results) {
    if (pipeline::frontend_ran(r)) {
      ++tracked;
      for (std::size_t c = 0; c < std::min(num_cameras, r.tracked_points.size()); ++c) {
        points[c] += static_cast<double>(r.tracked_points[c]);
      }
    }
    if (!r.pose || r.pose->observations_per_camera.size() != num_cameras) continue;
    ++with_pose;
    for (std::size_t c = 0; c < num_cameras; ++c) {
      observations[c] += r.pose->observations_per_camera[c];
      hosted[c] += r.pose->landmarks_hosted_per_camera[c];
    }
  }
  nlohmann::json cams = nlohmann::json::array();
  for (std::size_t c = 0; c < num_cameras; ++c) {
    const double per_tracked = tracked > 0 ? 1.0 / static_cast<double>(tracked) : 0.0;
    const double per_pose = with_pose > 0 ? 1.0 / static_cast<double>(with_pose) : 0.0;
    cams.push_back({{"camera", c},
                    {"frontend_points_mean", points[c] * per_tracked},
                    {"window_observations_mean", observations[c] * per_pose},
                    {"hosted_landmarks_mean", hosted[c] * per_pose}});
  }
  return cams;
}

eval::RunSummary summarize_run(const RunResult& result, const io::DatasetReader& dataset,
                               const camera::Calibration& calib, const RunDescription& description) {
  const std::vector<io::StampedPose> poses = result.trajectory();
  eval::RunSummary summary;
  summary.dataset = description.dataset_name;
  summary.frontend = result.frontend_name;
  summary.preset = description.preset;
  summary.device = result.device;
  for (const auto& res : calib.resolution) summary.pixels_per_frame += static_cast<int64_t>(res.x()) * res.y();
  summary.timing = eval::summarize_timing(pipeline::timed_records(result.frames), result.wall_time_s);
  if (!dataset.ground_truth().empty()) {
    std::vector<io::StampedPose> gt;
    for (const auto& g : dataset.ground_truth()) gt.push_back({g.t_ns, g.T_world_imu});
    try {
      const eval::TrajectoryEvaluation evaluation =
          eval::evaluate_trajectory(io::Trajectory{poses, io::TrajectoryTimeBase::Nanoseconds},
                                    io::Trajectory{gt, io::TrajectoryTimeBase::Nanoseconds});
      summary.ate_rmse_m = evaluation.ate.rmse;
      if (evaluation.rte.count > 0) summary.rte_rmse_m = evaluation.rte.rmse;
      summary.accuracy = eval::to_json(evaluation);
    } catch (const Error& e) {
      // A run that lost tracking early still has timings worth keeping; the reason goes on record.
      summary.accuracy = {{"error", e.what()}};
    }
  }
  nlohmann::json status_counts = nlohmann::json::object();
  std::size_t predicted = 0;
  for (const odometry::FrameResult& r : result.frames) {
    const char* name = odometry::frame_status_name(r.status);
    status_counts[name] = status_counts.value(name, 0) + 1;
    predicted += r.used_prediction ? 1 : 0;
  }
  nlohmann::json extra = {{"vkvio_version", std::string(version())},
                          {"dataset_path", dataset.info().root.string()},
                          {"synchronous", result.synchronous},
                          {"interrupted", result.interrupted},
                          {"frames_expected", result.frames_expected},
                          {"frames_pushed", result.frames.size()},
                          {"poses", poses.size()},
                          {"frame_status", status_counts},
                          // Frames tracked from IMU-predicted positions: threaded, how often the
                          // backend's state came in time (OdometryConfig::wait_for_prediction).
                          {"frames_with_prediction", predicted},
                          {"imu_samples_rejected", result.imu_samples_rejected},
                          {"cameras", per_camera_counts(result.frames, calib.num_cameras())},
                          {"warnings", result.warnings},
                          {"timing_definition", pipeline::timing_definition(result.odometry_config, result.playback)},
                          {"frames_released_late", result.frames_released_late},
                          {"dropped_frames", result.dropped_frames()},
                          {"health", to_json(result.health)}};
  if (description.extra.is_object()) {
    for (const auto& [key, value] : description.extra.items()) extra[key] = value;
  }
  summary.extra = std::move(extra);
  return summary;
}

eval::RunSummary write_run_directory(io::OutputFolder& files, const RunResult& result, const io::DatasetReader& dataset,
                                     const camera::Calibration& calib, const RunDescription& description) {
  const eval::RunSummary summary = summarize_run(result, dataset, calib, description);
  const std::vector<io::StampedPose> poses = result.trajectory();
  try {
    for (const auto& [name, format] : {std::pair{"trajectory.txt", io::TrajectoryFormat::Tum},
                                       std::pair{"trajectory.csv", io::TrajectoryFormat::Euroc}}) {
      const fs::path path = files.stage(name);
      io::write_trajectory(path, poses, format);
      mark_segments(path, result);
    }
    eval::write_frames_csv(files.stage("frames.csv"), pipeline::timed_records(result.frames));
    if (!dataset.ground_truth().empty()) {
      std::vector<io::StampedPose> gt;
      for (const auto& g : dataset.ground_truth()) gt.push_back({g.t_ns, g.T_world_imu});
      io::write_trajectory(files.stage("groundtruth.csv"), gt, io::TrajectoryFormat::Euroc);
    }
    eval::write_run_summary(files.stage("summary.json"), summary);  // staged last: renamed last
    files.commit();
  } catch (...) {
    files.discard();  // nothing half-written stays behind
    throw;
  }
  return summary;
}

void write_text_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = io::temporary_path_of(path);
  try {
    io::write_file_checked(temporary, text);
  } catch (const Error&) {
    std::error_code ec;
    fs::remove(temporary, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw make_error("{}: cannot rename {} into place: {}", path.string(), temporary.string(), ec.message());
  }
}

}  // namespace vkvio::pipeline
