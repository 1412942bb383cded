// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/cpu_frontend.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <utility>

#include "vkvio/core/cpu_model.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cpu/grid_detector.hpp"
#include "vkvio/frontend/cpu/patch_tracker.hpp"
#include "vkvio/frontend/frontend_contract.hpp"

namespace vkvio::frontend::cpu {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

int arena_concurrency(const FrontendConfig& config) {
  config.validate();
  return config.num_threads == 0 ? tbb::task_arena::automatic : config.num_threads;
}

}  // namespace

CpuFrontend::CpuFrontend(FrontendConfig config, const camera::Calibration& calibration)
    : config_(std::move(config)), rig_(calibration), arena_(arena_concurrency(config_)) {
  keypoints_.resize(rig_.num_cameras());
  templates_.resize(rig_.num_cameras());
  pyramids_.resize(rig_.num_cameras());
  previous_pyramids_.resize(rig_.num_cameras());
  calibrated_sizes_ = calibration.resolution;
  calibrated_sizes_.resize(rig_.num_cameras(), Eigen::Vector2i::Zero());
}

void CpuFrontend::set_depth_guess_m(double depth_m) { depth_guess_.set(depth_m); }

std::string CpuFrontend::device_name() const { return cpu_model(); }

bool CpuFrontend::masked(std::size_t cam, const Eigen::Vector2f& px) const { return is_masked(config_, cam, px); }

const std::vector<uint8_t>& CpuFrontend::nonoverlap_cells(std::size_t cam) {
  return nonoverlap_.cells(cam, depth_guess_.nonoverlap_depth_m(config_), rig_, grids_, image_sizes_[0]);
}

FrameObservations CpuFrontend::process(const FrameSet& frames, const KeypointsPerCamera* predicted_px) {
  const auto frame_start = Clock::now();
  const std::size_t num_cams = rig_.num_cameras();
  FrameStart frame = start_frame(frames, num_cams, calibrated_sizes_, image_sizes_);
  FrameObservations out = std::move(frame.observations);
  times_ = {};
  if (!frame.complete) {
    times_.total_ms = ms_since(frame_start);
    return out;
  }
  if (image_sizes_.empty()) {
    for (const Image16& image : frames.images) {
      image_sizes_.emplace_back(image.width(), image.height());
      grids_.push_back(make_cell_grid(image.width(), image.height(), config_.detection_grid_size_px));
    }
  }

  arena_.execute([&] {
    auto start = Clock::now();
    std::swap(pyramids_, previous_pyramids_);
    tbb::parallel_for(std::size_t{0}, num_cams, [&](std::size_t cam) {
      build_pyramid(frames.images[cam].view(), config_.pyramid_levels, pyramids_[cam]);
    });
    times_.pyramid_ms = ms_since(start);

    start = Clock::now();
    if (has_previous_) {
      track_all(predicted_px);
    } else {
      for (auto& cam_points : keypoints_) cam_points.clear();
      for (auto& cam_templates : templates_) cam_templates.clear();
    }
    times_.tracking_ms = ms_since(start);

    start = Clock::now();
    const std::size_t first_new_cam0 = keypoints_[0].size();
    detect(0, {});
    times_.detection_ms = ms_since(start);

    start = Clock::now();
    match_new_points(first_new_cam0);
    times_.matching_ms = ms_since(start);

    start = Clock::now();
    if (config_.detection_nonoverlap) {
      for (std::size_t cam = 1; cam < num_cams; ++cam) detect(cam, nonoverlap_cells(cam));
    }
    times_.detection_ms += ms_since(start);

    start = Clock::now();
    filter_epipolar();
    times_.matching_ms += ms_since(start);
  });
  has_previous_ = true;
  out.cams = keypoints_;
  times_.total_ms = ms_since(frame_start);
  return out;
}

void CpuFrontend::track_all(const KeypointsPerCamera* predicted_px) {
  struct Item {
    std::size_t cam;
    std::size_t index;
  };
  std::vector<Item> items;
  for (std::size_t cam = 0; cam < keypoints_.size(); ++cam) {
    for (std::size_t i = 0; i < keypoints_[cam].size(); ++i) items.push_back({cam, i});
  }
  std::vector<std::optional<Eigen::Vector2f>> results(items.size());
  std::vector<PointTemplates> new_templates(items.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, items.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      const Item& item = items[n];
      const Keypoint& kp = keypoints_[item.cam][item.index];
      Eigen::Vector2f guess = kp.px;
      if (predicted_px != nullptr && item.cam < predicted_px->size()) {
        if (const Keypoint* p = find_by_id((*predicted_px)[item.cam], kp.id)) guess = p->px;
      }
      if (masked(item.cam, kp.px)) continue;
      std::optional<Eigen::Vector2f> tracked =
          track_point(previous_pyramids_[item.cam], pyramids_[item.cam], kp.px, guess, config_,
                      &templates_[item.cam][item.index], &new_templates[n]);
      if (tracked && !masked(item.cam, *tracked)) results[n] = tracked;
    }
  });
  std::size_t n = 0;
  for (std::size_t cam = 0; cam < keypoints_.size(); ++cam) {
    std::vector<Keypoint> kept;
    std::vector<PointTemplates> kept_templates;
    kept.reserve(keypoints_[cam].size());
    kept_templates.reserve(keypoints_[cam].size());
    for (const Keypoint& kp : keypoints_[cam]) {
      if (results[n]) {
        kept.push_back({kp.id, *results[n], kp.score});
        kept_templates.push_back(std::move(new_templates[n]));
      }
      ++n;
    }
    keypoints_[cam] = std::move(kept);
    templates_[cam] = std::move(kept_templates);
  }
}

void CpuFrontend::detect(std::size_t cam, const std::vector<uint8_t>& skip_cell) {
  std::vector<Eigen::Vector2f> existing;
  existing.reserve(keypoints_[cam].size());
  for (const Keypoint& kp : keypoints_[cam]) existing.push_back(kp.px);
  const std::span<const MaskRect> masks =
      cam < config_.masks.size() ? std::span<const MaskRect>(config_.masks[cam]) : std::span<const MaskRect>();
  ids_.assign(detect_grid(pyramids_[cam].level(0), existing, config_, masks, skip_cell), keypoints_[cam]);
  templates_[cam].resize(keypoints_[cam].size());
}

void CpuFrontend::match_new_points(std::size_t first_new_cam0) {
  const std::size_t num_cams = keypoints_.size();
  const std::size_t num_new = keypoints_[0].size() - first_new_cam0;
  if (num_cams < 2 || num_new == 0) return;
  const std::size_t num_items = num_new * (num_cams - 1);
  std::vector<std::optional<Eigen::Vector2f>> results(num_items);
  std::vector<PointTemplates> new_templates(num_items);
  const double depth_m = depth_guess_.matching_depth_m(config_);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_items, 4), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      const std::size_t cam = 1 + n / num_new;
      const Keypoint& kp = keypoints_[0][first_new_cam0 + n % num_new];
      std::optional<Eigen::Vector2f> guess = kp.px;
      if (config_.matching_guess != MatchingGuess::SamePixel) guess = rig_.reproject(kp.px, 0, cam, depth_m);
      if (!guess || masked(cam, *guess)) continue;
      std::optional<Eigen::Vector2f> matched =
          track_point(pyramids_[0], pyramids_[cam], kp.px, *guess, config_, nullptr, &new_templates[n]);
      if (matched && !masked(cam, *matched)) results[n] = matched;
    }
  });
  for (std::size_t n = 0; n < num_items; ++n) {
    if (!results[n]) continue;
    const std::size_t cam = 1 + n / num_new;
    const Keypoint& kp = keypoints_[0][first_new_cam0 + n % num_new];
    keypoints_[cam].push_back({kp.id, *results[n], kp.score});
    templates_[cam].push_back(std::move(new_templates[n]));
  }
}

void CpuFrontend::filter_epipolar() {
  filter_against_cam0(keypoints_, rig_, config_,
                      [this](std::size_t cam, const std::vector<uint8_t>& drop) { remove_points(cam, drop); });
}

void CpuFrontend::remove_points(std::size_t cam, const std::vector<uint8_t>& drop) {
  std::vector<Keypoint>& points = keypoints_[cam];
  std::vector<PointTemplates>& templates = templates_[cam];
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (drop[i] != 0) continue;
    if (kept != i) {
      points[kept] = points[i];
      templates[kept] = std::move(templates[i]);
    }
    ++kept;
  }
  points.resize(kept);
  templates.resize(kept);
}

}  // namespace vkvio::frontend::cpu
