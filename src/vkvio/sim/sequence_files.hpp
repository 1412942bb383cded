// SPDX-License-Identifier: BSD-3-Clause
// The files of a simulated EuRoC/ASL sequence besides the images: the CSV lists, the IMU, the
// ground truth and sequence.json (how the sequence was made, for a reader and for reproducing it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/sim/imu_synthesis.hpp"
#include "vkvio/sim/pose_spline.hpp"
#include "vkvio/sim/scene.hpp"
#include "vkvio/sim/simulation.hpp"

namespace vkvio::sim {

/// OUT/mav0/cam<c>/data/<t_ns>.png (the folders are made on first use).
std::filesystem::path camera_image_path(const std::filesystem::path& out_dir, std::size_t camera, int64_t t_ns);

/// An EuRoC imu0/data.csv (t_ns, w xyz, a xyz); errors name the file and line.
std::vector<ImuSample> read_imu_csv(const std::filesystem::path& path);

void write_camera_csv(const std::filesystem::path& out_dir, std::size_t camera, const std::vector<int64_t>& stamps_ns);
void write_imu_csv(const std::filesystem::path& out_dir, const std::vector<ImuSample>& samples);
/// 17 columns (pose, velocity, true biases) at the synthesised IMU's times, or with a real IMU
/// 8 columns (pose) at 200 Hz over [begin, end].
void write_ground_truth_csv(const std::filesystem::path& out_dir, const PoseSpline& spline, const SynthesisedImu& imu,
                            bool real_imu, int64_t begin_ns, int64_t end_ns);

struct SequenceDescription {
  const SimulationOptions& options;
  const camera::Calibration& calibration;
  const Scene& scene;
  const std::vector<int64_t>& capture_ns;
  const std::vector<int64_t>& stamps_ns;
  const SimulationReport& report;
  bool real_imu = false;
  std::vector<double> valid_fraction;
};

/// OUT/sequence.json. Holds nothing that changes between identical runs (no timings, no output
/// path), so the same inputs and seed give the same bytes.
void write_sequence_json(const SequenceDescription& description);

}  // namespace vkvio::sim
