// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/trajectory_io.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/core/text_lines.hpp"
#include "vkvio/io/checked_file.hpp"

namespace vkvio::io {
namespace {

// Quaternions in files carry 6–10 digits; anything this far from unit norm is garbage, not rounding.
constexpr double kMaxQuaternionNormError = 1e-2;
constexpr double kMaxRotationOrthoError = 1e-2;

std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::optional<double> parse_double(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int64_t> parse_int64(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

using DataLine = NumberedLine;

/// The lines that carry data: no blank lines, no '#' comments, no leading header of non-numbers.
std::vector<DataLine> read_data_lines(const std::filesystem::path& path) {
  std::vector<DataLine> lines = read_content_lines(path, "trajectory file");
  // A header without '#' ("timestamp,p_x,...") starts with a letter; a data line with a number.
  const auto numeric_start = [](const DataLine& line) {
    const char c = line.text.front();
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
  };
  lines.erase(lines.begin(), std::find_if(lines.begin(), lines.end(), numeric_start));
  return lines;
}

TrajectoryFormat detect_from_line(const std::filesystem::path& path, const DataLine& line) {
  if (line.text.find(',') != std::string::npos) return TrajectoryFormat::Euroc;
  const std::size_t n = split_whitespace(line.text).size();
  if (n == 8) return TrajectoryFormat::Tum;
  if (n == 12) return TrajectoryFormat::Kitti;
  throw make_error(
      "{}:{}: cannot detect the trajectory format: {} whitespace-separated values (expected 8 for TUM "
      "'t tx ty tz qx qy qz qw' or 12 for KITTI 3x4 poses) and no commas (EuRoC CSV)",
      path.string(), line.number, n);
}

double number_at(const std::filesystem::path& path, const DataLine& line, std::string_view token, std::size_t column,
                 std::string_view what) {
  const auto value = parse_double(token);
  if (!value) {
    throw make_error("{}:{}: column {} ({}) = '{}' is not a finite number", path.string(), line.number, column + 1,
                     what, token);
  }
  return *value;
}

SO3d rotation_from_quaternion(const std::filesystem::path& path, const DataLine& line, double w, double x, double y,
                              double z) {
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  if (std::abs(norm - 1.0) > kMaxQuaternionNormError) {
    throw make_error("{}:{}: quaternion (w {}, x {}, y {}, z {}) has norm {:.6f}, expected 1", path.string(),
                     line.number, w, x, y, z, norm);
  }
  return SO3d(Eigen::Quaterniond(w, x, y, z));
}

StampedPose parse_tum(const std::filesystem::path& path, const DataLine& line) {
  const auto tokens = split_whitespace(line.text);
  if (tokens.size() != 8) {
    throw make_error("{}:{}: TUM line has {} values, expected 8 (t tx ty tz qx qy qz qw)", path.string(), line.number,
                     tokens.size());
  }
  const auto t_ns = parse_seconds_to_ns(tokens[0]);
  if (!t_ns)
    throw make_error("{}:{}: timestamp '{}' is not a number of seconds", path.string(), line.number, tokens[0]);
  static constexpr std::string_view kNames[] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  double v[8];
  for (std::size_t i = 1; i < 8; ++i) v[i] = number_at(path, line, tokens[i], i, kNames[i]);
  return {*t_ns, SE3d(rotation_from_quaternion(path, line, v[7], v[4], v[5], v[6]), Eigen::Vector3d(v[1], v[2], v[3]))};
}

StampedPose parse_euroc(const std::filesystem::path& path, const DataLine& line) {
  const auto tokens = split_commas(line.text);
  if (tokens.size() < 8) {
    throw make_error("{}:{}: EuRoC line has {} columns, expected at least 8 (t_ns,px,py,pz,qw,qx,qy,qz)", path.string(),
                     line.number, tokens.size());
  }
  std::optional<int64_t> t_ns = parse_int64(tokens[0]);
  if (!t_ns) {
    // Some tools write nanoseconds as a float ("1.4037e+18"): accept it, rounded. A fraction
    // ("1403715273.262142976") is seconds, not ns: read as ns it would be off by 1e9.
    if (const auto d = parse_double(tokens[0])) {
      if (*d != std::floor(*d)) {
        throw make_error(
            "{}:{}: timestamp '{}' has a fraction: EuRoC timestamps are integer nanoseconds (in seconds? "
            "multiply by 1e9, or write the TUM format)",
            path.string(), line.number, tokens[0]);
      }
      t_ns = static_cast<int64_t>(std::llround(*d));
    }
  }
  if (!t_ns)
    throw make_error("{}:{}: timestamp '{}' is not an integer of nanoseconds", path.string(), line.number, tokens[0]);
  static constexpr std::string_view kNames[] = {"t_ns", "px", "py", "pz", "qw", "qx", "qy", "qz"};
  double v[8];
  for (std::size_t i = 1; i < 8; ++i) v[i] = number_at(path, line, tokens[i], i, kNames[i]);
  return {*t_ns, SE3d(rotation_from_quaternion(path, line, v[4], v[5], v[6], v[7]), Eigen::Vector3d(v[1], v[2], v[3]))};
}

SE3d parse_kitti(const std::filesystem::path& path, const DataLine& line) {
  const auto tokens = split_whitespace(line.text);
  if (tokens.size() != 12) {
    throw make_error("{}:{}: KITTI line has {} values, expected 12 (3x4 pose, row-major)", path.string(), line.number,
                     tokens.size());
  }
  Eigen::Matrix<double, 3, 4> m;
  for (std::size_t i = 0; i < 12; ++i) {
    m(static_cast<Eigen::Index>(i / 4), static_cast<Eigen::Index>(i % 4)) =
        number_at(path, line, tokens[i], i, fmt::format("r{}{}", i / 4, i % 4));
  }
  const Eigen::Matrix3d R = m.leftCols<3>();
  const double ortho_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (ortho_error > kMaxRotationOrthoError || R.determinant() <= 0.0) {
    throw make_error("{}:{}: the 3x3 block is not a rotation (|RᵀR − I| = {:.3g}, det = {:.3g})", path.string(),
                     line.number, ortho_error, R.determinant());
  }
  // Project to the nearest rotation: files print 6–9 digits, and SO3 expects an exact one.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d R_exact = svd.matrixU() * svd.matrixV().transpose();
  return SE3d(SO3d(R_exact), m.col(3));
}

std::vector<int64_t> read_kitti_times(const std::filesystem::path& path) {
  std::vector<int64_t> times;
  for (const DataLine& line : read_data_lines(path)) {
    const auto tokens = split_whitespace(line.text);
    const auto t_ns = tokens.size() == 1 ? parse_seconds_to_ns(tokens[0]) : std::nullopt;
    if (!t_ns)
      throw make_error("{}:{}: expected one time in seconds, found '{}'", path.string(), line.number, line.text);
    times.push_back(*t_ns);
  }
  return times;
}

/// Exact decimal seconds for integer nanoseconds ("-0.000000001", "1403715274.312143104").
std::string format_seconds(int64_t t_ns) {
  const bool negative = t_ns < 0;
  const uint64_t magnitude = negative ? static_cast<uint64_t>(-(t_ns + 1)) + 1 : static_cast<uint64_t>(t_ns);
  return fmt::format("{}{}.{:09d}", negative ? "-" : "", magnitude / 1'000'000'000ULL, magnitude % 1'000'000'000ULL);
}

}  // namespace

std::string_view to_string(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::Auto: return "auto";
    case TrajectoryFormat::Tum: return "tum";
    case TrajectoryFormat::Euroc: return "euroc";
    case TrajectoryFormat::Kitti: return "kitti";
  }
  return "unknown";
}

TrajectoryFormat parse_trajectory_format(std::string_view name) {
  for (const auto f :
       {TrajectoryFormat::Auto, TrajectoryFormat::Tum, TrajectoryFormat::Euroc, TrajectoryFormat::Kitti}) {
    if (name == to_string(f)) return f;
  }
  throw make_error("trajectory format '{}' is not known (expected auto, tum, euroc or kitti)", name);
}

std::optional<int64_t> parse_seconds_to_ns(std::string_view text) {
  text = trim_blanks(text);
  if (text.empty()) return std::nullopt;
  if (text.find_first_of("eEnN") != std::string_view::npos) {
    // Exponent (or inf/nan): go through double; ns resolution may be lost for epoch times.
    const auto d = parse_double(text);
    if (!d || std::abs(*d) > 9.2e9) return std::nullopt;
    return static_cast<int64_t>(std::llround(*d * 1e9));
  }
  bool negative = false;
  if (text.front() == '-' || text.front() == '+') {
    negative = text.front() == '-';
    text.remove_prefix(1);
  }
  const std::size_t dot = text.find('.');
  const std::string_view whole = text.substr(0, dot);
  std::string_view frac = dot == std::string_view::npos ? std::string_view() : text.substr(dot + 1);
  if (whole.empty() && frac.empty()) return std::nullopt;
  int64_t seconds = 0;
  if (!whole.empty()) {
    const auto s = parse_int64(whole);
    if (!s || *s < 0 || *s > 9'000'000'000LL) return std::nullopt;
    seconds = *s;
  }
  int64_t frac_ns = 0;
  int64_t scale = 100'000'000;
  bool round_up = false;
  for (std::size_t i = 0; i < frac.size(); ++i) {
    const char c = frac[i];
    if (c < '0' || c > '9') return std::nullopt;
    if (i < 9) {
      frac_ns += (c - '0') * scale;
      scale /= 10;
    } else if (i == 9) {
      round_up = c >= '5';
    }
  }
  int64_t t_ns = seconds * 1'000'000'000LL + frac_ns + (round_up ? 1 : 0);
  return negative ? -t_ns : t_ns;
}

TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path) {
  const auto lines = read_data_lines(path);
  if (lines.empty()) throw make_error("{}: no poses in trajectory file", path.string());
  return detect_from_line(path, lines.front());
}

Trajectory read_trajectory(const std::filesystem::path& path, TrajectoryFormat format,
                           const std::optional<std::filesystem::path>& kitti_times_path) {
  const auto lines = read_data_lines(path);
  if (lines.empty()) throw make_error("{}: no poses in trajectory file", path.string());
  if (format == TrajectoryFormat::Auto) format = detect_from_line(path, lines.front());

  Trajectory trajectory;
  trajectory.poses.reserve(lines.size());
  switch (format) {
    case TrajectoryFormat::Tum:
      for (const DataLine& line : lines) trajectory.poses.push_back(parse_tum(path, line));
      break;
    case TrajectoryFormat::Euroc:
      for (const DataLine& line : lines) trajectory.poses.push_back(parse_euroc(path, line));
      break;
    case TrajectoryFormat::Kitti: {
      std::vector<int64_t> times;
      if (kitti_times_path) {
        times = read_kitti_times(*kitti_times_path);
        if (times.size() != lines.size()) {
          throw make_error("{}: {} times for {} poses in {}", kitti_times_path->string(), times.size(), lines.size(),
                           path.string());
        }
      } else {
        trajectory.time_base = TrajectoryTimeBase::FrameIndex;
      }
      for (std::size_t i = 0; i < lines.size(); ++i) {
        trajectory.poses.push_back(
            {kitti_times_path ? times[i] : static_cast<int64_t>(i), parse_kitti(path, lines[i])});
      }
      break;
    }
    case TrajectoryFormat::Auto: VKVIO_ENSURE(false, "format detection returned Auto");
  }
  return trajectory;
}

void write_trajectory(const std::filesystem::path& path, const std::vector<StampedPose>& poses,
                      TrajectoryFormat format) {
  VKVIO_ENSURE(format != TrajectoryFormat::Auto, "write_trajectory needs a concrete format");
  std::string text;
  if (format == TrajectoryFormat::Tum) text += "# timestamp[s] tx ty tz qx qy qz qw\n";
  if (format == TrajectoryFormat::Euroc) {
    text += "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n";
  }
  for (const StampedPose& pose : poses) {
    const Eigen::Vector3d& p = pose.T_world_body.translation();
    const Eigen::Quaterniond& q = pose.T_world_body.so3().unit_quaternion();
    switch (format) {
      case TrajectoryFormat::Tum:
        text += fmt::format("{} {} {} {} {} {} {} {}\n", format_seconds(pose.t_ns), p.x(), p.y(), p.z(), q.x(), q.y(),
                            q.z(), q.w());
        break;
      case TrajectoryFormat::Euroc:
        text += fmt::format("{},{},{},{},{},{},{},{}\n", pose.t_ns, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
        break;
      case TrajectoryFormat::Kitti: {
        const Eigen::Matrix3d R = pose.T_world_body.so3().matrix();
        text += fmt::format("{} {} {} {} {} {} {} {} {} {} {} {}\n", R(0, 0), R(0, 1), R(0, 2), p.x(), R(1, 0), R(1, 1),
                            R(1, 2), p.y(), R(2, 0), R(2, 1), R(2, 2), p.z());
        break;
      }
      case TrajectoryFormat::Auto: break;
    }
  }
  write_file_checked(path, text);  // every write checked: a full disk is an error naming the file
}

}  // namespace vkvio::io
