// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/result_reader.hpp"

#include <algorithm>
#include <optional>

#include "vkvio/frontend/frontend_contract.hpp"
#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"

namespace vkvio::frontend::vulkan {

ResultReader::ResultReader(const FrameLayout& layout, const FrontendConfig& config, const RigGeometry& rig,
                           gpu::Buffer& readback)
    : layout_(&layout), config_(&config), rig_(&rig), readback_(&readback) {}

std::vector<NewKeypoint> ResultReader::fresh_detections(const std::byte* base, std::size_t cam) const {
  const FrameLayout& l = *layout_;
  std::vector<NewKeypoint> fresh;
  const auto* slots = reinterpret_cast<const DetectionSlot*>(base + l.results_detections) + l.cell_offset[cam] * l.k;
  const auto cells = static_cast<uint32_t>(l.grids[cam].num_cells());
  for (uint32_t s = 0; s < cells * l.k; ++s) {
    if (slots[s].score != 0) {
      fresh.push_back({static_cast<int>(s / l.k), slots[s].x(), slots[s].y(), static_cast<int>(slots[s].score)});
    }
  }
  return fresh;
}

void ResultReader::read(const FrameState& state, KeypointsPerCamera& keypoints, KeypointIdAllocator& ids) const {
  const FrameLayout& l = *layout_;
  readback_->invalidate();
  const std::byte* base = readback_->mapped().data();
  const std::size_t num_cams = keypoints.size();

  if (state.has_previous) {
    for (std::size_t cam = 0; cam < num_cams; ++cam) {
      const auto* outputs = reinterpret_cast<const TrackOutput*>(base + l.results_tracks) + cam * l.points_capacity;
      const std::vector<uint32_t>& sources = state.track_sources[cam];
      std::vector<Keypoint> kept;
      kept.reserve(sources.size());
      for (std::size_t i = 0; i < sources.size(); ++i) {
        if (outputs[i].accepted == 0) continue;
        const Keypoint& kp = keypoints[cam][sources[i]];
        kept.push_back({kp.id, Eigen::Vector2f(outputs[i].x, outputs[i].y), kp.score});
      }
      keypoints[cam] = std::move(kept);
    }
  }

  // cam0's detections get ids in slot order (cell, then rank = the id order), then their matches.
  const std::size_t first_new = keypoints[0].size();
  ids.assign(fresh_detections(base, 0), keypoints[0]);
  std::vector<std::size_t> first_match(num_cams, 0);
  for (std::size_t cam = 0; cam < num_cams; ++cam) first_match[cam] = keypoints[cam].size();
  if (num_cams > 1 && l.cells0() > 0) read_matches(base, state, first_new, keypoints);
  if (config_->detection_nonoverlap) {
    for (std::size_t cam = 1; cam < num_cams; ++cam) {
      std::vector<NewKeypoint> fresh = fresh_detections(base, cam);
      if (state.others_detected_first) {
        drop_matched_cells(fresh, cam, std::span<const Keypoint>(keypoints[cam]).subspan(first_match[cam]));
      }
      ids.assign(std::move(fresh), keypoints[cam]);
    }
  }
}

void ResultReader::read_matches(const std::byte* base, const FrameState& state, std::size_t first_new,
                                KeypointsPerCamera& keypoints) const {
  const FrameLayout& l = *layout_;
  const uint32_t cells0 = l.cells0();
  const auto* slots = reinterpret_cast<const DetectionSlot*>(base + l.results_detections);
  std::vector<uint32_t> new_index(cells0 * l.k, 0);  // slot → index among this frame's cam0 detections
  for (uint32_t s = 0, n = 0; s < cells0 * l.k; ++s) {
    if (slots[s].score != 0) new_index[s] = n++;
  }
  const bool from_slots = config_->matching_guess == MatchingGuess::SamePixel;
  for (std::size_t cam = 1; cam < keypoints.size(); ++cam) {
    const auto* matches = reinterpret_cast<const TrackOutput*>(base + l.results_matches) + cam * cells0 * l.k;
    if (from_slots) {
      for (uint32_t s = 0; s < cells0 * l.k; ++s) {
        if (slots[s].score == 0 || matches[s].accepted == 0) continue;
        const Keypoint& kp = keypoints[0][first_new + new_index[s]];
        keypoints[cam].push_back({kp.id, Eigen::Vector2f(matches[s].x, matches[s].y), kp.score});
      }
    } else {
      const std::vector<uint32_t>& sources = state.match_sources[cam];
      for (std::size_t i = 0; i < sources.size(); ++i) {
        if (matches[i].accepted == 0) continue;
        const Keypoint& kp = keypoints[0][first_new + new_index[sources[i]]];
        keypoints[cam].push_back({kp.id, Eigen::Vector2f(matches[i].x, matches[i].y), kp.score});
      }
    }
  }
}

void ResultReader::drop_matched_cells(std::vector<NewKeypoint>& fresh, std::size_t cam,
                                      std::span<const Keypoint> points) const {
  if (points.empty() || fresh.empty()) return;
  const CellGrid& grid = layout_->grids[cam];
  std::vector<uint8_t> occupied(static_cast<std::size_t>(grid.num_cells()), 0);
  for (const Keypoint& kp : points) {  // the CPU frontend's rule (grid_detector.cpp): the cell of each point
    const int cell = grid.cell_of(kp.px);
    if (cell >= 0) occupied[static_cast<std::size_t>(cell)] = 1;
  }
  std::erase_if(fresh, [&](const NewKeypoint& p) { return occupied[static_cast<std::size_t>(p.cell)] != 0; });
}

void ResultReader::filter(KeypointsPerCamera& keypoints) const {
  // Epipolar check against cam0, then duplicate tracks, on the host: the CPU frontend's
  // rule, in the one place both frontends share (frontend_contract.hpp).
  filter_against_cam0(keypoints, *rig_, *config_,
                      [&](std::size_t cam, const std::vector<uint8_t>& drop) { erase_marked(keypoints[cam], drop); });
}

}  // namespace vkvio::frontend::vulkan
