// SPDX-License-Identifier: BSD-3-Clause
// Faults the simulator can put into a sequence, so tests and users can see what the VIO does
// with them: dropped frames or images, black, saturated or blind cameras, exposure changes,
// motion blur, IMU gaps, camera timestamp jitter and a camera–IMU time offset.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vkvio::sim {

/// Frame indices: "3", "10-20", "40-" (to the end), comma separated.
class FrameSelection {
 public:
  FrameSelection() = default;
  /// Throws vkvio::Error naming `option` and the bad item.
  static FrameSelection parse(std::string_view text, std::string_view option);
  [[nodiscard]] bool contains(int frame) const;
  [[nodiscard]] bool empty() const { return ranges_.empty(); }
  [[nodiscard]] std::string to_string() const;
  /// The smallest frame index selected (0 when empty).
  [[nodiscard]] int first_frame() const;

 private:
  std::vector<std::pair<int, int>> ranges_;  ///< inclusive; second −1 = open end
};

/// "CAM:FRAMES", e.g. "1:10-20".
struct CameraFrames {
  int camera = 0;
  FrameSelection frames;
  static CameraFrames parse(std::string_view text, std::string_view option);
};

struct ExposureChange {
  FrameSelection frames;
  double gain = 1.0;
  static ExposureChange parse(std::string_view text, std::string_view option);  ///< "FRAMES:GAIN"
};

struct TimeSpan {
  double start_s = 0.0;  ///< after the first frame
  double duration_s = 0.0;
  static TimeSpan parse(std::string_view text, std::string_view option);  ///< "START_S:DURATION_S"
};

struct BlindCamera {
  int camera = 0;
  double from_s = 0.0;                                                       ///< after the first frame
  static BlindCamera parse(std::string_view text, std::string_view option);  ///< "CAM:FROM_S"
};

struct Faults {
  FrameSelection dropped_frames;             ///< no image of any camera, no data.csv line
  std::vector<CameraFrames> dropped_images;  ///< listed in camK/data.csv but the PNG is missing
  std::vector<CameraFrames> black;           ///< every pixel 0
  std::vector<CameraFrames> saturated;       ///< every pixel 255
  std::vector<BlindCamera> blind;            ///< lens covered: dark grey plus sensor noise from then on
  std::vector<ExposureChange> exposure;      ///< radiance × gain
  double motion_blur_ms = 0.0;               ///< exposure time the image is integrated over
  int motion_blur_samples = 8;
  std::vector<TimeSpan> imu_gaps;    ///< IMU samples left out
  double timestamp_jitter_ms = 0.0;  ///< σ of the written camera timestamps' error
  double time_offset_ms = 0.0;       ///< written camera time = capture time + offset

  [[nodiscard]] bool image_dropped(int camera, int frame) const;
  [[nodiscard]] bool black_image(int camera, int frame) const;
  [[nodiscard]] bool saturated_image(int camera, int frame) const;
  [[nodiscard]] bool blind_at(int camera, double t_s) const;
  [[nodiscard]] double gain(int frame) const;
  [[nodiscard]] bool in_imu_gap(double t_s) const;
  [[nodiscard]] bool any() const;
};

}  // namespace vkvio::sim
