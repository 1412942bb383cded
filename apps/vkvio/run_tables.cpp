// SPDX-License-Identifier: BSD-3-Clause
#include "run_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "vkvio/core/error.hpp"
#include "vkvio/pipeline/run_output.hpp"

namespace vkvio::app {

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
    std::vector<std::string> line{r.dataset, r.frontend,
                                  fmt::format("{:.2f}", static_cast<double>(r.pixels_per_frame) * 1e-6)};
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
  pipeline::write_text_file_atomically(path, text);  // checked, never left cut short
}

}  // namespace vkvio::app
