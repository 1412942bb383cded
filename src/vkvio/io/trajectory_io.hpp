// SPDX-License-Identifier: BSD-3-Clause
// Trajectory files in the three formats evaluation tools speak: TUM, EuRoC/ASL CSV and KITTI.
// Layouts are described in docs/file_formats.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "vkvio/core/se3.hpp"

namespace vkvio::io {

/// A body pose in the world at one time.
struct StampedPose {
  int64_t t_ns = 0;
  SE3d T_world_body;
};

/// What the `t_ns` of a trajectory mean: time, or (KITTI without a times file) the frame index.
enum class TrajectoryTimeBase { Nanoseconds, FrameIndex };

struct Trajectory {
  std::vector<StampedPose> poses;  ///< in file order (time order is checked by evaluation)
  TrajectoryTimeBase time_base = TrajectoryTimeBase::Nanoseconds;
};

enum class TrajectoryFormat {
  Auto,   ///< detected from the first data line: commas → EuRoC, 8 numbers → TUM, 12 → KITTI
  Tum,    ///< `t_s tx ty tz qx qy qz qw`, whitespace separated
  Euroc,  ///< `t_ns,px,py,pz,qw,qx,qy,qz[,...]`, extra columns ignored
  Kitti,  ///< 12 numbers: the 3×4 matrix [R|t] row-major; times from a times file or the index
};

[[nodiscard]] std::string_view to_string(TrajectoryFormat format);
/// Parses "auto", "tum", "euroc" or "kitti"; throws vkvio::Error naming the accepted values.
[[nodiscard]] TrajectoryFormat parse_trajectory_format(std::string_view name);

/// Reads a trajectory file. Lines starting with '#' and blank lines are skipped; one header line
/// of non-numbers at the top is skipped too (EuRoC files often carry one without '#').
/// For KITTI, `kitti_times_path` (one time in seconds per line, as KITTI's times.txt) gives the
/// timestamps; without it the frame index is used and time_base is FrameIndex.
/// Throws vkvio::Error "<file>:<line>: ..." on malformed input.
[[nodiscard]] Trajectory read_trajectory(const std::filesystem::path& path,
                                         TrajectoryFormat format = TrajectoryFormat::Auto,
                                         const std::optional<std::filesystem::path>& kitti_times_path = {});

/// Detects the format from the file's first data line; throws when it fits none.
[[nodiscard]] TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path);

/// Writes a trajectory with full precision (timestamps exact, doubles shortest round-trip).
/// TUM and EuRoC carry a '#' header line; KITTI carries none (its tools expect bare matrices).
void write_trajectory(const std::filesystem::path& path, const std::vector<StampedPose>& poses,
                      TrajectoryFormat format);

/// Parses a decimal seconds string ("1403715274.312143104", "1.4e9") to integer nanoseconds,
/// exactly when it has no exponent. Returns nullopt when it is not a number.
[[nodiscard]] std::optional<int64_t> parse_seconds_to_ns(std::string_view text);

}  // namespace vkvio::io
