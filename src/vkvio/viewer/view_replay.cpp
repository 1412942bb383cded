// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/view_replay.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <thread>

#include "vkvio/core/error.hpp"
#include "vkvio/eval/run_files.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/mcap_file.hpp"
#include "vkvio/io/ros2_schemas.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::viewer {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool stopped(const ReplayOptions& options) { return options.stop != nullptr && options.stop->load(); }

/// Waits until sensor time `t_ns` is due on the replay's clock; false when stopped meanwhile.
class Pacer {
 public:
  Pacer(const ReplayOptions& options, int64_t first_t_ns) : options_(options), first_t_ns_(first_t_ns) {}
  bool wait_for(int64_t t_ns) {
    if (options_.rate > 0.0) {
      const auto due = started_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                      static_cast<double>(t_ns - first_t_ns_) * 1e-9 / options_.rate));
      while (Clock::now() < due && !stopped(options_)) {
        std::this_thread::sleep_for(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(50)));
      }
    }
    return !stopped(options_);
  }

 private:
  const ReplayOptions& options_;
  int64_t first_t_ns_;
  Clock::time_point started_ = Clock::now();
};

void say(const ReplayOptions& options, const std::string& line) {
  if (options.on_status) options.on_status(line);
}

void serve_until_stopped(const ReplayOptions& options) {
  if (options.exit_at_end) {
    std::this_thread::sleep_for(options.view.transport.tick_period * 3);  // the last tick goes out
    return;
  }
  say(options, "viewer: replay done; still serving the last state (Ctrl-C ends)");
  while (!stopped(options)) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

/// The calibration the run was made with (summary.json extra.calibration), for the camera
/// frames; an empty one when it is not there any more.
camera::Calibration run_calibration(const fs::path& dir, const ReplayOptions& options) {
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.contains("extra") || !summary["extra"].contains("calibration") ||
      !summary["extra"]["calibration"].is_string()) {
    return {};
  }
  const std::string path = summary["extra"]["calibration"].get<std::string>();
  try {
    return io::load_calibration(path);
  } catch (const Error& e) {
    emit_warning(options.on_warning,
                 fmt::format("{}: no camera frames in the view: {}", (dir / "summary.json").string(), e.what()));
    return {};
  }
}

void replay_run_directory(const fs::path& dir, const ReplayOptions& options) {
  const fs::path trajectory_file = dir / "trajectory.csv";
  if (!fs::is_regular_file(trajectory_file)) {
    throw make_error("{}: not a run directory (no trajectory.csv) and not an MCAP file", dir.string());
  }
  std::map<int64_t, SE3d> poses;
  for (const io::StampedPose& p : io::read_trajectory(trajectory_file, io::TrajectoryFormat::Euroc).poses) {
    poses[p.t_ns] = p.T_world_body;
  }
  std::vector<odometry::FrameResult> results;
  if (fs::is_regular_file(dir / "frames.csv")) {
    for (const eval::FrameRecord& f : eval::read_frames_csv(dir / "frames.csv")) {
      odometry::FrameResult r;
      r.t_ns = f.t_ns;
      r.frontend_times.total_ms = f.frontend_ms;
      r.backend_ms = f.backend_ms;
      r.end_to_end_ms = f.e2e_ms;
      results.push_back(std::move(r));
    }
  } else {
    for (const auto& [t_ns, T] : poses) results.emplace_back().t_ns = t_ns;
  }
  for (odometry::FrameResult& r : results) {
    if (const auto it = poses.find(r.t_ns); it != poses.end()) {
      r.pose.emplace();
      r.pose->t_ns = r.t_ns;
      r.pose->T_world_imu = it->second;
    }
  }
  if (results.empty()) throw make_error("{}: the run directory has no frames", dir.string());
  std::vector<io::GroundTruthPose> ground_truth;
  if (fs::is_regular_file(dir / "groundtruth.csv")) {
    for (const io::StampedPose& p : io::read_trajectory(dir / "groundtruth.csv", io::TrajectoryFormat::Euroc).poses) {
      ground_truth.push_back({p.t_ns, p.T_world_body});
    }
  }
  LiveView view(run_calibration(dir, options), std::move(ground_truth), options.view);
  view.start();
  say(options, fmt::format("viewer: {} (replaying {}, {} frames)", view.url(), dir.string(), results.size()));
  Pacer pacer(options, results.front().t_ns);
  for (const odometry::FrameResult& r : results) {
    if (!pacer.wait_for(r.t_ns)) return;
    view.push_result(r);
  }
  serve_until_stopped(options);
}

struct McapItem {
  uint32_t channel = 0;
  int64_t t_ns = 0;
  io::BagMessageRef ref;
};

void replay_mcap(const fs::path& file, const ReplayOptions& options) {
  io::McapFile mcap(file);
  std::vector<McapItem> items;
  std::map<std::size_t, uint32_t> channel_of_topic;
  std::vector<std::pair<std::string, std::string>> topics;
  const io::BagScanResult scan = mcap.scan(
      [&](std::size_t topic) {  // asked again for each message: decided once per topic
        if (const auto it = channel_of_topic.find(topic); it != channel_of_topic.end()) return it->second != 0;
        const io::BagTopic& t = mcap.topics()[topic];
        channel_of_topic[topic] = 0;
        try {
          (void)io::ros2msg_schema(t.type);
        } catch (const Error&) {
          emit_warning(options.on_warning, fmt::format("{}: topic {} ({}): no schema for this type here, not replayed",
                                                       file.string(), t.name, t.type));
          return false;
        }
        topics.emplace_back(t.name, t.type);
        channel_of_topic[topic] = static_cast<uint32_t>(topics.size());
        return true;
      },
      [&](const io::BagMessage& m) {
        items.push_back({channel_of_topic.at(m.topic), m.receive_t_ns, m.ref});
      },
      [](uint64_t, uint64_t) {});
  if (items.empty()) {
    throw make_error("{}: no message to replay{}", file.string(),
                     scan.complete ? "" : fmt::format(" ({})", scan.stopped_reason));
  }
  if (!scan.complete) {
    emit_warning(options.on_warning,
                 fmt::format("{}; replaying the {} messages before it", scan.stopped_reason, items.size()));
  }
  std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
  FoxgloveServer server(ros2_channels(topics), options.view.transport, "vkvio-view");
  server.start();
  say(options, fmt::format("viewer: http://{}:{}/ (replaying {}, {} messages on {} topics)",
                           options.view.transport.host, server.port(), file.string(), items.size(), topics.size()));
  Pacer pacer(options, items.front().t_ns);
  for (const McapItem& item : items) {
    if (!pacer.wait_for(item.t_ns)) return;
    server.enqueue(item.channel, static_cast<uint64_t>(std::max<int64_t>(0, item.t_ns)), mcap.read(item.ref));
  }
  serve_until_stopped(options);
}

}  // namespace

void replay(const fs::path& input, const ReplayOptions& options) {
  if (!(options.rate >= 0.0))
    throw make_error("--rate {}: expected a speed factor > 0 (0 = as fast as possible)", options.rate);
  if (fs::is_directory(input)) {
    replay_run_directory(input, options);
  } else if (fs::is_regular_file(input)) {
    replay_mcap(input, options);
  } else {
    throw make_error("{}: no such run directory or MCAP file", input.string());
  }
}

}  // namespace vkvio::viewer
