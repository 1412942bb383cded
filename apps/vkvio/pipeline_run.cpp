// SPDX-License-Identifier: BSD-3-Clause
#include "pipeline_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <optional>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cpu/cpu_frontend.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/odometry/frame_records.hpp"
// The Vulkan frontend arrives separately from the rest; without it `--frontend vulkan` says so.
#if VKVIO_WITH_VULKAN && __has_include("vkvio/frontend/vulkan/vulkan_frontend.hpp")
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#define VKVIO_APP_HAS_VULKAN_FRONTEND 1
#else
#define VKVIO_APP_HAS_VULKAN_FRONTEND 0
#endif

namespace vkvio::app {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown CPU";
}

std::unique_ptr<frontend::Frontend> make_app_frontend(const std::string& kind, const std::string& device,
                                                      const frontend::FrontendConfig& config,
                                                      const camera::Calibration& calib, std::string& device_out) {
  if (kind == "vulkan") {
#if VKVIO_APP_HAS_VULKAN_FRONTEND
    gpu::ContextOptions options;
    options.device = device;
    auto fe = std::make_unique<frontend::vulkan::VulkanFrontend>(config, calib, options);
    device_out = fe->device_info().name;
    return fe;
#else
    throw Error("--frontend vulkan: this build has no Vulkan frontend (VKVIO_WITH_VULKAN=OFF or not built yet)");
#endif
  }
  if (!device.empty()) throw make_error("--device {}: only the vulkan frontend runs on a device", device);
  device_out = cpu_model();
  return frontend::make_frontend(kind, config, calib);
}

void use_backend_depth_guess(odometry::OdometryConfig& config) {
  config.apply_depth_guess = [](frontend::Frontend& frontend, double depth_m) {
    if (auto* cpu = dynamic_cast<frontend::cpu::CpuFrontend*>(&frontend)) cpu->set_depth_guess_m(depth_m);
#if VKVIO_APP_HAS_VULKAN_FRONTEND
    if (auto* gpu = dynamic_cast<frontend::vulkan::VulkanFrontend*>(&frontend)) gpu->set_depth_guess_m(depth_m);
#endif
  };
}

void feed_dataset(const io::DatasetReader& dataset, io::FrameStream& stream, odometry::Odometry& odometry,
                  const std::function<void()>& after_push, odometry::PlaybackClock* clock) {
  const std::vector<ImuSample>& imu = dataset.imu();
  std::size_t next_imu = 0;
  while (auto frames = stream.next()) {
    const auto available_at = clock ? std::optional(clock->wait_until_due(frames->t_ns)) : std::nullopt;
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frames->t_ns)) {
      odometry.push_imu(imu[next_imu++]);
    }
    if (available_at && clock->realtime()) {
      odometry.push_frame_set(std::move(*frames), *available_at);
    } else {
      odometry.push_frame_set(std::move(*frames));
    }
    if (after_push) after_push();
  }
  while (next_imu < imu.size()) odometry.push_imu(imu[next_imu++]);
  odometry.finish();
}

bool was_tracked(const odometry::FrameResult& r) { return odometry::frontend_ran(r); }

eval::FrameRecord to_record(const odometry::FrameResult& r) { return odometry::to_frame_record(r); }

nlohmann::json per_camera_counts(const std::vector<odometry::FrameResult>& results, std::size_t num_cameras) {
  std::vector<double> points(num_cameras, 0.0), observations(num_cameras, 0.0), hosted(num_cameras, 0.0);
  std::size_t tracked = 0, with_pose = 0;
  for (const odometry::FrameResult& r : results) {
    if (was_tracked(r)) {
      ++tracked;
      for (std::size_t c = 0; c < std::min(num_cameras, r.tracked_points.size()); ++c) {
        points[c] += static_cast<double>(r.tracked_points[c]);
      }
    }
    if (!r.pose || r.pose->observations_per_camera.size() != num_cameras) continue;
    ++with_pose;
    for (std::size_t c = 0; c < num_cameras; ++c) {
      observations[c] += r.pose->observations_per_camera[c];
      hosted[c] += r.pose->landmarks_hosted_per_camera[c];
    }
  }
  nlohmann::json cams = nlohmann::json::array();
  for (std::size_t c = 0; c < num_cameras; ++c) {
    const double per_tracked = tracked > 0 ? 1.0 / static_cast<double>(tracked) : 0.0;
    const double per_pose = with_pose > 0 ? 1.0 / static_cast<double>(with_pose) : 0.0;
    cams.push_back({{"camera", c},
                    {"frontend_points_mean", points[c] * per_tracked},
                    {"window_observations_mean", observations[c] * per_pose},
                    {"hosted_landmarks_mean", hosted[c] * per_pose}});
  }
  return cams;
}

void sort_by_pixels_per_frame(std::vector<eval::RunSummary>& runs) {
  std::stable_sort(runs.begin(), runs.end(), [](const eval::RunSummary& a, const eval::RunSummary& b) {
    return a.pixels_per_frame < b.pixels_per_frame;
  });
}

std::string format_camera_table(const std::vector<eval::RunSummary>& runs) {
  std::size_t max_cams = 0;
  for (const eval::RunSummary& r : runs) {
    if (r.extra.is_object() && r.extra.contains("cameras")) max_cams = std::max(max_cams, r.extra["cameras"].size());
  }
  if (max_cams == 0) return "";
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> header{"Seq.", "Frontend", "Mpx", "Poses"};
  for (std::size_t c = 0; c < max_cams; ++c) header.push_back(fmt::format("cam{} pts/obs/host", c));
  cells.push_back(header);
  for (const eval::RunSummary& r : runs) {
    std::vector<std::string> line{r.dataset, r.frontend, fmt::format("{:.2f}", static_cast<double>(r.pixels_per_frame) * 1e-6)};
    const bool has = r.extra.is_object();
    line.push_back(has && r.extra.contains("poses") && r.extra.contains("frames_pushed")
                       ? fmt::format("{}/{}", r.extra["poses"].get<long>(), r.extra["frames_pushed"].get<long>())
                       : "-");
    for (std::size_t c = 0; c < max_cams; ++c) {
      if (!has || !r.extra.contains("cameras") || c >= r.extra["cameras"].size()) {
        line.push_back("");
        continue;
      }
      const nlohmann::json& cam = r.extra["cameras"][c];
      line.push_back(fmt::format("{:.0f}/{:.0f}/{:.0f}", cam.value("frontend_points_mean", 0.0),
                                 cam.value("window_observations_mean", 0.0), cam.value("hosted_landmarks_mean", 0.0)));
    }
    cells.push_back(line);
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c) width[c] = std::max(width[c], line[c].size());
  }
  std::string out = "per camera: frontend points per frame / backend window observations / landmarks hosted (means)\n";
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c) {
      if (c != 0) out.append("  ");
      if (c >= 2) out.append(width[c] - line[c].size(), ' ');
      out.append(line[c]);
      if (c < 2) out.append(width[c] - line[c].size(), ' ');
    }
    out.append("\n");
  }
  return out;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw make_error("{}: cannot open for writing", path.string());
  out << text;
  if (!out) throw make_error("{}: write failed", path.string());
}

}  // namespace vkvio::app
