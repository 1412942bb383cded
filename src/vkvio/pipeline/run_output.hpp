// SPDX-License-Identifier: BSD-3-Clause
// A run's directory (docs/file_formats.md): trajectory.txt/.csv, frames.csv, groundtruth.csv and
// summary.json. Every file is written under a temporary name in the same folder and renamed,
// summary.json last, so a run killed while writing never leaves files that look complete.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/eval/run_files.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/output_folder.hpp"
#include "vkvio/pipeline/run_session.hpp"

namespace vkvio::pipeline {

/// The files a run directory may hold (a folder holding any of them holds a run).
[[nodiscard]] const std::vector<std::string>& run_file_names();

/// Makes `dir` ready for a run before any work starts: creates and locks it (io::OutputFolder:
/// another writer is refused naming its PID), removes the temporaries a killed run left (in the
/// folder's warnings), refuses one that holds the files of another run unless `overwrite` (then
/// removes them), and checks that a file can be created in it. Throws vkvio::Error naming the
/// folder and the reason. Keep the folder until the run is written: it holds the lock.
[[nodiscard]] io::OutputFolder prepare_run_directory(const std::filesystem::path& dir, bool overwrite);

/// What summary.json says that the result does not know.
struct RunDescription {
  std::string dataset_name;  ///< the table's row key, e.g. "V1_01_easy"
  std::string preset = "default";
  nlohmann::json extra = nlohmann::json::object();  ///< merged into summary "extra" (paths, version)
};

/// "V1_01_easy/mav0" → "V1_01_easy"; otherwise the folder's own name.
[[nodiscard]] std::string dataset_name_of(const std::filesystem::path& root);

/// summary.json's "cameras": per camera, the mean over tracked frames of the points the frontend
/// delivered, and over frames with a pose the mean of the backend window's observations made by
/// that camera and of the landmarks it hosts.
[[nodiscard]] nlohmann::json per_camera_counts(const std::vector<odometry::FrameResult>& results,
                                               std::size_t num_cameras);

/// The summary of a run (timing, ATE/RTE against the dataset's ground truth when it has one, the
/// counts in "extra"). A trajectory that cannot be evaluated gives null ATE/RTE and
/// accuracy {"error": reason}.
[[nodiscard]] eval::RunSummary summarize_run(const RunResult& result, const io::DatasetReader& dataset,
                                             const camera::Calibration& calib, const RunDescription& description);

/// Writes the run directory `folder` (made ready with prepare_run_directory) and returns its
/// summary. Every file is staged and checked (a full disk is an error naming the file, and no
/// file is left under its final name half-written); summary.json is renamed into place last.
eval::RunSummary write_run_directory(io::OutputFolder& folder, const RunResult& result,
                                     const io::DatasetReader& dataset, const camera::Calibration& calib,
                                     const RunDescription& description);

/// Writes `text` to `path` through a temporary file in the same folder; throws naming the file.
void write_text_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace vkvio::pipeline
