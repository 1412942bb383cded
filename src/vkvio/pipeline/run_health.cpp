// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/run_health.hpp"

#include <fmt/core.h>

#include <set>

#include "vkvio/core/time.hpp"

namespace vkvio::pipeline {
namespace {

bool vision_contributed(odometry::FrameHealth health) {
  return health == odometry::FrameHealth::Ok || health == odometry::FrameHealth::Degraded;
}

/// The states in the order a reader expects them.
const std::vector<odometry::FrameHealth>& all_states() {
  using odometry::FrameHealth;
  static const std::vector<FrameHealth> states{FrameHealth::Ok, FrameHealth::Degraded, FrameHealth::Lost,
                                               FrameHealth::NotInitialised, FrameHealth::Dropped};
  return states;
}

}  // namespace

RunHealth summarize_health(const std::vector<odometry::FrameResult>& results, double max_vision_gap_s,
                           double max_vision_start_s) {
  RunHealth health;
  health.max_vision_gap_s = max_vision_gap_s;
  health.max_vision_start_s = max_vision_start_s;
  for (const odometry::FrameHealth state : all_states())
    health.frames_per_state[odometry::frame_health_name(state)] = 0;
  std::set<int> segments;
  for (const odometry::FrameResult& r : results) {
    const std::string state = odometry::frame_health_name(r.health);
    ++health.frames_per_state[state];
    if (!r.health_reason.empty()) ++health.reasons_per_state[state][r.health_reason];
    if (r.pose) {
      ++health.poses;
      segments.insert(r.segment);
    }
  }
  health.segments = static_cast<int>(segments.size());
  if (results.empty()) return health;

  // Spans between frames vision contributed to, the run's last frame standing in at the end.
  int64_t from_t_ns = results.front().t_ns;
  bool any = false;
  const auto consider = [&](int64_t to_t_ns) {
    if (!any) {
      health.vision_start_s = ns_to_s(to_t_ns - from_t_ns);
      return;
    }
    const double span_s = ns_to_s(to_t_ns - from_t_ns);
    if (span_s > health.longest_vision_gap_s) {
      health.longest_vision_gap_s = span_s;
      health.vision_gap_from_t_ns = from_t_ns;
      health.vision_gap_to_t_ns = to_t_ns;
    }
  };
  for (const odometry::FrameResult& r : results) {
    if (!vision_contributed(r.health)) continue;
    consider(r.t_ns);
    from_t_ns = r.t_ns;
    any = true;
  }
  consider(results.back().t_ns);  // the tail (or, without vision, the whole run as its start)

  if (health.poses == 0) {
    health.vision_failed = true;
    health.failure = fmt::format("no frame of {} got a pose", results.size());
  } else if (!any) {
    health.vision_failed = true;
    health.failure = fmt::format("vision contributed to no frame of {}: every pose is IMU-only", results.size());
  } else if (health.vision_start_s > max_vision_start_s) {
    health.vision_failed = true;
    health.failure = fmt::format("vision contributed nothing for the first {:.2f} s (allowed {:g} s)",
                                 health.vision_start_s, max_vision_start_s);
  } else if (health.longest_vision_gap_s > max_vision_gap_s) {
    health.vision_failed = true;
    health.failure = fmt::format(
        "vision contributed nothing for {:.2f} s (t_ns {} to {}; allowed {:g} s): the poses there are IMU-only or "
        "missing",
        health.longest_vision_gap_s, health.vision_gap_from_t_ns, health.vision_gap_to_t_ns, max_vision_gap_s);
  }
  return health;
}

nlohmann::json to_json(const RunHealth& health) {
  nlohmann::json reasons = nlohmann::json::object();
  for (const auto& [state, counts] : health.reasons_per_state) reasons[state] = counts;
  return {{"frames", health.frames_per_state},
          {"reasons", reasons},
          {"segments", health.segments},
          {"vision_start_s", health.vision_start_s},
          {"max_vision_start_s", health.max_vision_start_s},
          {"longest_vision_gap_s", health.longest_vision_gap_s},
          {"vision_gap_from_t_ns", health.vision_gap_from_t_ns},
          {"vision_gap_to_t_ns", health.vision_gap_to_t_ns},
          {"max_vision_gap_s", health.max_vision_gap_s},
          {"vision_failed", health.vision_failed},
          {"failure", health.failure}};
}

std::string format_health_line(const RunHealth& health) {
  std::string line = "health:";
  bool first = true;
  for (const odometry::FrameHealth state : all_states()) {
    const std::string name = odometry::frame_health_name(state);
    const auto count = health.frames_per_state.find(name);
    line += fmt::format("{} {} {}", first ? "" : ",", count == health.frames_per_state.end() ? 0 : count->second, name);
    first = false;
    const auto reasons = health.reasons_per_state.find(name);
    if (reasons == health.reasons_per_state.end() || reasons->second.empty()) continue;
    std::string why;
    for (const auto& [reason, n] : reasons->second) why += fmt::format("{}{} {}", why.empty() ? "" : ", ", reason, n);
    line += fmt::format(" ({})", why);
  }
  line += fmt::format("; {} segment{}; vision from {:.2f} s, longest span without it {:.2f} s", health.segments,
                      health.segments == 1 ? "" : "s", health.vision_start_s, health.longest_vision_gap_s);
  return line;
}

}  // namespace vkvio::pipeline
