// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/faults.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "vkvio/core/error.hpp"
#include "vkvio/core/text_lines.hpp"

namespace vkvio::sim {
namespace {

int parse_int(std::string_view s, std::string_view option, std::string_view whole) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < 0) {
    throw make_error("{} '{}': '{}' is not a non-negative integer", option, whole, s);
  }
  return v;
}

double parse_double(std::string_view s, std::string_view option, std::string_view whole) {
  const std::string text(s);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    throw make_error("{} '{}': '{}' is not a number", option, whole, s);
  }
  return v;
}

/// Splits "A:B" at the first colon.
std::pair<std::string_view, std::string_view> split_colon(std::string_view text, std::string_view option,
                                                          std::string_view form) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) throw make_error("{} '{}': expected {}", option, text, form);
  return {trim_blanks(text.substr(0, colon)), trim_blanks(text.substr(colon + 1))};
}

bool listed(const std::vector<CameraFrames>& list, int camera, int frame) {
  for (const CameraFrames& c : list) {
    if (c.camera == camera && c.frames.contains(frame)) return true;
  }
  return false;
}

}  // namespace

FrameSelection FrameSelection::parse(std::string_view text, std::string_view option) {
  FrameSelection sel;
  for (std::string_view item : split_commas(text)) {
    if (item.empty()) throw make_error("{} '{}': empty item", option, text);
    const auto dash = item.find('-');
    if (dash == std::string_view::npos) {
      const int f = parse_int(item, option, text);
      sel.ranges_.emplace_back(f, f);
      continue;
    }
    const int first = parse_int(item.substr(0, dash), option, text);
    const std::string_view rest = item.substr(dash + 1);
    const int last = rest.empty() ? -1 : parse_int(rest, option, text);
    if (last != -1 && last < first) throw make_error("{} '{}': range {} ends before it starts", option, text, item);
    sel.ranges_.emplace_back(first, last);
  }
  return sel;
}

bool FrameSelection::contains(int frame) const {
  for (const auto& [first, last] : ranges_) {
    if (frame >= first && (last == -1 || frame <= last)) return true;
  }
  return false;
}

int FrameSelection::first_frame() const {
  int first = ranges_.empty() ? 0 : ranges_.front().first;
  for (const auto& range : ranges_) first = std::min(first, range.first);
  return first;
}

std::string FrameSelection::to_string() const {
  std::string s;
  for (const auto& [first, last] : ranges_) {
    if (!s.empty()) s += ",";
    s += first == last ? fmt::format("{}", first)
                       : (last == -1 ? fmt::format("{}-", first) : fmt::format("{}-{}", first, last));
  }
  return s;
}

CameraFrames CameraFrames::parse(std::string_view text, std::string_view option) {
  const auto [cam, frames] = split_colon(text, option, "CAM:FRAMES, e.g. 1:10-20");
  return {parse_int(cam, option, text), FrameSelection::parse(frames, option)};
}

ExposureChange ExposureChange::parse(std::string_view text, std::string_view option) {
  const auto [frames, gain] = split_colon(text, option, "FRAMES:GAIN, e.g. 40-60:0.5");
  ExposureChange e{FrameSelection::parse(frames, option), parse_double(gain, option, text)};
  if (!(e.gain >= 0.0)) throw make_error("{} '{}': the gain must be ≥ 0", option, text);
  return e;
}

TimeSpan TimeSpan::parse(std::string_view text, std::string_view option) {
  const auto [start, duration] = split_colon(text, option, "START_S:DURATION_S, e.g. 5:0.5");
  TimeSpan s{parse_double(start, option, text), parse_double(duration, option, text)};
  if (s.start_s < 0.0 || !(s.duration_s > 0.0)) {
    throw make_error("{} '{}': the start must be ≥ 0 and the duration > 0", option, text);
  }
  return s;
}

BlindCamera BlindCamera::parse(std::string_view text, std::string_view option) {
  const auto [cam, from] = split_colon(text, option, "CAM:FROM_S, e.g. 1:4.5");
  BlindCamera b{parse_int(cam, option, text), parse_double(from, option, text)};
  if (b.from_s < 0.0) throw make_error("{} '{}': the time must be ≥ 0", option, text);
  return b;
}

bool Faults::image_dropped(int camera, int frame) const { return listed(dropped_images, camera, frame); }
bool Faults::black_image(int camera, int frame) const { return listed(black, camera, frame); }
bool Faults::saturated_image(int camera, int frame) const { return listed(saturated, camera, frame); }

bool Faults::blind_at(int camera, double t_s) const {
  for (const BlindCamera& b : blind) {
    if (b.camera == camera && t_s >= b.from_s) return true;
  }
  return false;
}

double Faults::gain(int frame) const {
  double g = 1.0;
  for (const ExposureChange& e : exposure) {
    if (e.frames.contains(frame)) g *= e.gain;
  }
  return g;
}

bool Faults::in_imu_gap(double t_s) const {
  for (const TimeSpan& s : imu_gaps) {
    if (t_s >= s.start_s && t_s < s.start_s + s.duration_s) return true;
  }
  return false;
}

bool Faults::any() const {
  return !dropped_frames.empty() || !dropped_images.empty() || !black.empty() || !saturated.empty() || !blind.empty() ||
         !exposure.empty() || motion_blur_ms > 0.0 || !imu_gaps.empty() || timestamp_jitter_ms > 0.0 ||
         time_offset_ms != 0.0;
}

}  // namespace vkvio::sim
