// SPDX-License-Identifier: BSD-3-Clause
// The part of the Frontend contract (frontend.hpp) that does not depend on where the work runs,
// written once and called by the CPU and the Vulkan frontend alike, so that both reject, skip and
// filter frames identically: the start of every process() (camera count, missing images, image
// sizes against the calibration and the sequence), the backend's depth guess, and the final
// filter of cameras ≥ 1 against cam0 (epipolar check, then duplicate tracks).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/rig_geometry.hpp"

namespace vkvio::frontend {

/// The frame's observations (its time, index and one empty keypoint list per camera) and whether
/// every image is present: Basalt skips incomplete frames, and tracking resumes from the last
/// complete one.
struct FrameStart {
  FrameObservations observations;
  bool complete = false;
};

/// Throws vkvio::Error naming the frame when it does not hold one image per calibrated camera, or
/// when a complete frame's image size differs from `sequence_sizes` (the sizes the frontend was
/// set up for; empty before its first frame) or, before the first frame, from the calibration's
/// resolution in `calibrated_sizes` (0×0 or a missing entry: not given).
FrameStart start_frame(const FrameSet& frames, std::size_t num_cameras,
                       const std::vector<Eigen::Vector2i>& calibrated_sizes,
                       const std::vector<Eigen::Vector2i>& sequence_sizes);

/// The backend's average scene depth (Frontend::set_depth_guess_m), until given none.
class DepthGuess {
 public:
  /// Non-finite or non-positive depths are ignored (a backend without landmarks yet).
  void set(double depth_m);
  /// The depth of reprojection matching guesses: the backend's with REPROJ_AVG_DEPTH once given,
  /// else the config's matching_default_depth_m.
  [[nodiscard]] double matching_depth_m(const FrontendConfig& config) const;
  /// The depth of the non-overlap cell masks: the backend's once given, else the default depth.
  [[nodiscard]] double nonoverlap_depth_m(const FrontendConfig& config) const;

 private:
  std::optional<double> depth_m_;
};

/// The last step of every frame: for each camera ≥ 1, the points whose epipolar error against
/// their cam0 twin exceeds config.epipolar_error (or that do not unproject; a point without a cam0
/// twin is kept), then, once those are gone, its duplicate tracks (duplicate_tracks.hpp).
/// `remove(cam, drop)` removes camera `cam`'s points where `drop` is 1, keeping the others' order
/// (and whatever the frontend keeps beside each point); `keypoints` is read after each removal.
void filter_against_cam0(const KeypointsPerCamera& keypoints, const RigGeometry& rig, const FrontendConfig& config,
                         const std::function<void(std::size_t cam, const std::vector<uint8_t>& drop)>& remove);

/// Removes the points where `drop` is 1, keeping the others' order.
void erase_marked(std::vector<Keypoint>& points, const std::vector<uint8_t>& drop);

}  // namespace vkvio::frontend
