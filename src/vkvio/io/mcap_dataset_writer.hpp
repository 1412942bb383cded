// SPDX-License-Identifier: BSD-3-Clause
// Writes any dataset (a folder layout, a ROS 1/2 bag) as a ROS 2 MCAP recording: cameras as
// sensor_msgs/msg/Image on /camK/image_raw (mono8 where every pixel came from an 8-bit source,
// else mono16), the IMU as sensor_msgs/msg/Imu on /imu0, CDR-encoded, log time = header stamp.
// Lossless: reading the file back gives the same images, stamps and IMU samples bit for bit, so
// a run on it gives the folder's trajectory (tests/bags).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>

#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/mcap_writer.hpp"

namespace vkvio::io {

struct McapWriteStats {
  std::size_t frames = 0;
  std::size_t imu_samples = 0;
  uint64_t bytes = 0;
};

/// Writes `out` (through a temporary renamed at the end; refuses an existing file).
/// `on_frame(done, total)` after each frame. Throws vkvio::Error naming the file.
McapWriteStats write_mcap_dataset(const DatasetReader& dataset, const std::filesystem::path& out,
                                  const McapWriterOptions& options,
                                  const std::function<void(std::size_t, std::size_t)>& on_frame = {});

}  // namespace vkvio::io
