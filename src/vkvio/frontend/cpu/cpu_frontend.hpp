// SPDX-License-Identifier: BSD-3-Clause
// The CPU reference frontend (Basalt's frame-to-frame flow with the Monado fork's N-camera and non-overlap changes):
// per frame, build pyramids → track every camera's points from the previous frame → detect in
// cam0's empty cells → match the new cam0 points into every other camera → detect in the cells of
// other cameras that cam0 does not see → epipolar filter against cam0. TBB parallelises cameras,
// points and cells; every result goes to a fixed slot, so the output does not depend on threads.
#pragma once

#include <tbb/task_arena.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/cpu/image_pyramid.hpp"
#include "vkvio/frontend/cpu/patch_tracker.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_contract.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"
#include "vkvio/frontend/nonoverlap_cells.hpp"
#include "vkvio/frontend/rig_geometry.hpp"

namespace vkvio::frontend::cpu {

class CpuFrontend final : public Frontend {
 public:
  /// Validates `config` (vkvio::Error naming the field) and the calibration.
  CpuFrontend(FrontendConfig config, const camera::Calibration& calibration);

  /// A frame with a missing (empty) image is skipped as Basalt does: the result has no
  /// keypoints and the state stays at the last complete frame. A wrong number of cameras or an
  /// image size that changes within the sequence or differs from the calibration's resolution
  /// throws vkvio::Error.
  FrameObservations process(const FrameSet& frames, const KeypointsPerCamera* predicted_px = nullptr) override;
  [[nodiscard]] const FrontendStageTimes& last_times() const override { return times_; }
  [[nodiscard]] std::string name() const override { return "cpu"; }

  void set_depth_guess_m(double depth_m) override;
  [[nodiscard]] std::string device_name() const override;

  [[nodiscard]] const FrontendConfig& config() const { return config_; }
  /// Pyramids of the last processed frame, one per camera (for parity tests).
  [[nodiscard]] const std::vector<ImagePyramid>& pyramids() const { return pyramids_; }

 private:
  void track_all(const KeypointsPerCamera* predicted_px);
  void detect(std::size_t cam, const std::vector<uint8_t>& skip_cell);
  void match_new_points(std::size_t first_new_cam0);
  /// Epipolar check of cameras ≥ 1 against cam0, then their duplicate tracks (duplicate_tracks.hpp).
  void filter_epipolar();
  /// Drops camera `cam`'s points (and their templates) where `drop` is 1.
  void remove_points(std::size_t cam, const std::vector<uint8_t>& drop);
  [[nodiscard]] bool masked(std::size_t cam, const Eigen::Vector2f& px) const;
  const std::vector<uint8_t>& nonoverlap_cells(std::size_t cam);

  FrontendConfig config_;
  RigGeometry rig_;
  tbb::task_arena arena_;
  std::vector<ImagePyramid> pyramids_;
  std::vector<ImagePyramid> previous_pyramids_;
  KeypointsPerCamera keypoints_;  ///< per camera, ascending id
  /// Per camera, beside keypoints_: the point's templates on the current pyramid (empty for new
  /// detections), reused by the next frame's forward pass.
  std::vector<std::vector<PointTemplates>> templates_;
  KeypointIdAllocator ids_;
  std::vector<CellGrid> grids_;
  std::vector<Eigen::Vector2i> image_sizes_;
  std::vector<Eigen::Vector2i> calibrated_sizes_;  ///< from the calibration; 0×0 = not given
  DepthGuess depth_guess_;
  NonOverlapCells nonoverlap_;
  bool has_previous_ = false;
  FrontendStageTimes times_;
};

}  // namespace vkvio::frontend::cpu
