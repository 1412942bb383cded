// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/looped_dataset.hpp"

#include <algorithm>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

int64_t median_interval_ns(const std::vector<int64_t>& t_ns) {
  std::vector<int64_t> intervals;
  intervals.reserve(t_ns.size() - 1);
  for (std::size_t i = 1; i < t_ns.size(); ++i) intervals.push_back(t_ns[i] - t_ns[i - 1]);
  std::nth_element(intervals.begin(), intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2),
                   intervals.end());
  return intervals[intervals.size() / 2];
}

/// Lap k's copy of `samples`: those before first + period (lap 0 also those before first), shifted.
template <typename Sample>
void append_lap(const std::vector<Sample>& samples, int64_t first_t_ns, int64_t period_ns, std::size_t lap,
                std::vector<Sample>& out) {
  const int64_t shift_ns = static_cast<int64_t>(lap) * period_ns;
  for (Sample sample : samples) {
    if (sample.t_ns >= first_t_ns + period_ns) break;
    if (lap > 0 && sample.t_ns < first_t_ns) continue;
    sample.t_ns += shift_ns;
    out.push_back(sample);
  }
}

}  // namespace

LoopedDataset::LoopedDataset(std::unique_ptr<DatasetReader> inner, std::size_t laps)
    : inner_(std::move(inner)), laps_(laps), info_(inner_->info()) {
  const std::vector<int64_t>& lap_t_ns = inner_->frame_timestamps_ns();
  if (laps_ == 0) throw make_error("{}: looped playback needs at least 1 lap", info_.root.string());
  if (lap_t_ns.size() < 2) {
    throw make_error("{}: looped playback needs at least 2 frames, the dataset has {}", info_.root.string(),
                     lap_t_ns.size());
  }
  const int64_t first_t_ns = lap_t_ns.front();
  period_ns_ = lap_t_ns.back() - first_t_ns + median_interval_ns(lap_t_ns);
  // A lap's samples must fit int64 after the shift: ~290 years of laps.
  if (static_cast<double>(lap_t_ns.back()) + static_cast<double>(laps_) * static_cast<double>(period_ns_) > 9.2e18) {
    throw make_error("{}: {} laps of {} ns overflow the nanosecond clock", info_.root.string(), laps_, period_ns_);
  }
  frame_t_ns_.reserve(lap_t_ns.size() * laps_);
  for (std::size_t lap = 0; lap < laps_; ++lap) {
    for (const int64_t t_ns : lap_t_ns) frame_t_ns_.push_back(t_ns + static_cast<int64_t>(lap) * period_ns_);
    append_lap(inner_->imu(), first_t_ns, period_ns_, lap, imu_);
    append_lap(inner_->ground_truth(), first_t_ns, period_ns_, lap, ground_truth_);
  }
  info_.num_frames = frame_t_ns_.size();
  info_.num_dropped_frames *= laps_;
}

FrameSet LoopedDataset::load_frame(std::size_t index) const {
  VKVIO_ENSURE(index < frame_t_ns_.size(), "frame {} of {}", index, frame_t_ns_.size());
  FrameSet frames = inner_->load_frame(index % frames_per_lap());
  frames.t_ns = frame_t_ns_[index];
  frames.frame_index = index;
  return frames;
}

std::filesystem::path LoopedDataset::image_path(std::size_t index, std::size_t camera) const {
  return inner_->image_path(index % frames_per_lap(), camera);
}

std::size_t LoopedDataset::lap_of(int64_t t_ns) const {
  const int64_t since_first_ns = t_ns - frame_t_ns_.front();
  if (since_first_ns <= 0) return 0;
  return std::min(laps_ - 1, static_cast<std::size_t>(since_first_ns / period_ns_));
}

}  // namespace vkvio::io
