// SPDX-License-Identifier: BSD-3-Clause
// Writes any dataset (a ROS bag, another layout) in the EuRoC/ASL layout, losslessly: reading the
// written folder gives the same images, timestamps and IMU samples bit for bit.
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>

#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

struct AslWriteStats {
  std::size_t frames = 0;
  std::size_t imu_samples = 0;
  std::size_t ground_truth_poses = 0;
  std::size_t frames_expected = 0;
  bool interrupted = false;  ///< `stop` ended it early: the frame lists hold the frames written
};

/// Writes `out`/mav0/camK/{data.csv, data/<t_ns>.png}, imu0/data.csv and, when the dataset has
/// ground truth, state_groundtruth_estimate0/data.csv (t, p, q wxyz). An image whose pixels are
/// all multiples of 256 (8-bit input) is written as an 8-bit PNG, others as 16-bit. IMU values are
/// written with the shortest text that reads back as the same double. `on_frame(done, total)` is
/// called after each frame. Throws vkvio::Error naming the file that cannot be written; refuses
/// an `out` that already holds mav0/. `stop` (a signal handler's flag) set ends the frames early:
/// what was written is a complete, shorter dataset.
AslWriteStats write_asl_dataset(const DatasetReader& dataset, const std::filesystem::path& out,
                                const std::function<void(std::size_t, std::size_t)>& on_frame = {},
                                const std::atomic<bool>* stop = nullptr);

}  // namespace vkvio::io
