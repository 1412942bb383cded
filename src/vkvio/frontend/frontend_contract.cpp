// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/frontend_contract.hpp"

#include <algorithm>
#include <cmath>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/duplicate_tracks.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"

namespace vkvio::frontend {

FrameStart start_frame(const FrameSet& frames, std::size_t num_cameras,
                       const std::vector<Eigen::Vector2i>& calibrated_sizes,
                       const std::vector<Eigen::Vector2i>& sequence_sizes) {
  if (frames.num_cameras() != num_cameras) {
    throw make_error("frame {} (t_ns {}): {} images for a calibration of {} cameras", frames.frame_index, frames.t_ns,
                     frames.num_cameras(), num_cameras);
  }
  FrameStart start;
  start.observations.t_ns = frames.t_ns;
  start.observations.frame_index = frames.frame_index;
  start.observations.cams.resize(num_cameras);
  start.complete =
      std::none_of(frames.images.begin(), frames.images.end(), [](const Image16& im) { return im.empty(); });
  if (!start.complete) return start;
  for (std::size_t cam = 0; cam < num_cameras; ++cam) {
    const Image16& image = frames.images[cam];
    if (sequence_sizes.empty()) {
      // The first frame sets the frontend up: a wrong calibration must stop it here, not produce
      // tracks through a camera model of another resolution.
      if (cam >= calibrated_sizes.size() || calibrated_sizes[cam] == Eigen::Vector2i::Zero()) continue;
      const Eigen::Vector2i& calibrated = calibrated_sizes[cam];
      if (calibrated.x() != image.width() || calibrated.y() != image.height()) {
        throw make_error(
            "frame {}: camera {} image is {}x{} but the calibration's resolution is {}x{} (wrong calibration?)",
            frames.frame_index, cam, image.width(), image.height(), calibrated.x(), calibrated.y());
      }
    } else if (image.width() != sequence_sizes[cam].x() || image.height() != sequence_sizes[cam].y()) {
      throw make_error("frame {} (t_ns {}): camera {} image is {}x{}, the sequence started with {}x{}",
                       frames.frame_index, frames.t_ns, cam, image.width(), image.height(), sequence_sizes[cam].x(),
                       sequence_sizes[cam].y());
    }
  }
  return start;
}

void DepthGuess::set(double depth_m) {
  if (std::isfinite(depth_m) && depth_m > 0) depth_m_ = depth_m;
}

double DepthGuess::matching_depth_m(const FrontendConfig& config) const {
  return depth_m_ && config.matching_guess == MatchingGuess::ReprojectAverageDepth ? *depth_m_
                                                                                   : config.matching_default_depth_m;
}

double DepthGuess::nonoverlap_depth_m(const FrontendConfig& config) const {
  return depth_m_.value_or(config.matching_default_depth_m);
}

void filter_against_cam0(const KeypointsPerCamera& keypoints, const RigGeometry& rig, const FrontendConfig& config,
                         const std::function<void(std::size_t cam, const std::vector<uint8_t>& drop)>& remove) {
  const std::vector<Keypoint>& cam0 = keypoints[0];
  for (std::size_t cam = 1; cam < keypoints.size(); ++cam) {
    const std::vector<Keypoint>& points = keypoints[cam];
    std::vector<uint8_t> drop(points.size(), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      // A cam-i-only track has nothing to be checked against.
      if (const Keypoint* in_cam0 = find_by_id(cam0, points[i].id)) {
        const std::optional<float> error = rig.epipolar_error(in_cam0->px, cam, points[i].px);
        drop[i] = !error || *error > config.epipolar_error;
      }
    }
    remove(cam, drop);
    remove(cam, duplicate_tracks(keypoints[cam], cam0, config.duplicate_track_radius_px));
  }
}

void erase_marked(std::vector<Keypoint>& points, const std::vector<uint8_t>& drop) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (drop[i] == 0) points[kept++] = points[i];
  }
  points.resize(kept);
}

}  // namespace vkvio::frontend
