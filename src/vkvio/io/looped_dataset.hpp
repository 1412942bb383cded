// SPDX-License-Identifier: BSD-3-Clause
// A recording played several times in a row as one long recording: the input of long runs (memory
// and queue checks over tens of minutes from a sequence of seconds; bench/long_run_bench.cpp).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

/// Plays `inner` `laps` times. Lap k is lap 0 shifted by k × lap_period_ns(), where the period is
/// the frame span plus one median frame interval, so the step from a lap's last frame to the next
/// lap's first looks like any other. Each lap carries the IMU samples and ground-truth poses of
/// [first frame, first frame + period) (lap 0 also those before its first frame), so every stream
/// keeps increasing. The seam is seamless only for a recording that ends where it starts (e.g. a
/// static one, or a closed loop). IMU and ground truth are held whole (laps × the lap's samples);
/// frames are decoded on demand from `inner`.
class LoopedDataset final : public DatasetReader {
 public:
  /// Throws vkvio::Error when `laps` is 0 or `inner` has fewer than 2 frames.
  LoopedDataset(std::unique_ptr<DatasetReader> inner, std::size_t laps);

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const std::vector<int64_t>& frame_timestamps_ns() const override { return frame_t_ns_; }
  /// Frame `index % frames_per_lap()` of `inner`, with this dataset's time and index.
  [[nodiscard]] FrameSet load_frame(std::size_t index) const override;
  [[nodiscard]] const std::vector<ImuSample>& imu() const override { return imu_; }
  [[nodiscard]] const std::vector<GroundTruthPose>& ground_truth() const override { return ground_truth_; }
  [[nodiscard]] std::filesystem::path image_path(std::size_t index, std::size_t camera) const override;

  [[nodiscard]] std::size_t laps() const { return laps_; }
  [[nodiscard]] std::size_t frames_per_lap() const { return inner_->frame_timestamps_ns().size(); }
  [[nodiscard]] int64_t lap_period_ns() const { return period_ns_; }
  /// The lap that sensor time `t_ns` falls in (0 before the first lap's end).
  [[nodiscard]] std::size_t lap_of(int64_t t_ns) const;

 private:
  std::unique_ptr<DatasetReader> inner_;
  std::size_t laps_ = 0;
  int64_t period_ns_ = 0;
  DatasetInfo info_;
  std::vector<int64_t> frame_t_ns_;
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthPose> ground_truth_;
};

}  // namespace vkvio::io
