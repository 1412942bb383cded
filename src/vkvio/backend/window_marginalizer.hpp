// SPDX-License-Identifier: BSD-3-Clause
// Square-root marginalisation of the oldest states and surplus keyframes.
#pragma once

#include <tbb/task_group.h>

#include <map>
#include <set>
#include <vector>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/sliding_window.hpp"

namespace vkvio::backend {

struct MarginalizationInput {
  std::map<int64_t, int> num_points_connected;  ///< this frame's observations per host keyframe
  std::map<int64_t, int> num_points_kf;         ///< landmarks created per keyframe
  std::set<KeypointId> lost_landmarks;          ///< not observed in the newest frame
};

struct MarginalizationResult {
  bool marginalized = false;
  std::set<int64_t> frames_removed;     ///< frames no longer in the window at all
  std::set<int64_t> keyframes_removed;  ///< keyframes whose pose was marginalised
  int num_landmarks = 0;                ///< landmarks marginalised (blocks in the stacked system)
  /// Their ids: every observation of theirs is in the prior now.
  std::vector<KeypointId> landmarks_removed;
  // Wall time of the phases (ms).
  double linearize_ms = 0;  ///< landmark blocks of the marginalised landmarks
  double stack_ms = 0;      ///< the stacked [J | r] of blocks, IMU factors and prior
  double qr_ms = 0;         ///< square-root marginalisation (Householder QR), the part not hidden behind the update
  double update_ms = 0;     ///< window and landmark bookkeeping, beside the QR
};

/// A marginalisation's new prior while its QR still runs as a task. The window's bookkeeping is
/// already done, but window.prior stays the old one (columns that no longer match the window)
/// until install(): the caller overlaps the QR with work that does not read the prior (the
/// estimate, the average depth, the next frame's preparation). The task also forms the new
/// prior's JᵀJ (the optimiser's, see adopt_prior_hessian()), off the next optimisation's first
/// landmark pass. Waits for the QR when destroyed.
template <typename Scalar>
class PendingPrior {
 public:
  using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  PendingPrior() = default;
  PendingPrior(const PendingPrior&) = delete;
  PendingPrior& operator=(const PendingPrior&) = delete;
  ~PendingPrior() noexcept;

  [[nodiscard]] bool pending() const { return pending_; }
  /// Starts the QR of `stacked` (which it keeps) in a task, and with `with_hessian` the JᵀJ of
  /// its result after it. Must not be pending.
  void start(MatX stacked, std::vector<int> marg_cols, std::vector<int> keep_cols, bool with_hessian = false);
  /// Waits for the QR, then makes its result window.prior, re-expressed around the window's
  /// linearisation points (r ← r − J δ). Adds the time spent waiting to *wait_ms and the rest to
  /// *update_ms. With `hessian` (and with_hessian at start()), moves the prior's JᵀJ there. Does
  /// nothing and returns false when not pending.
  bool install(SlidingWindow<Scalar>& window, double* wait_ms, double* update_ms, MatX* hessian = nullptr);

 private:
  tbb::task_group task_;
  MatX stacked_;
  std::vector<int> marg_cols_;
  std::vector<int> keep_cols_;
  SqrtPrior<Scalar> prior_;
  MatX hessian_;  ///< prior_.J's JᵀJ, with with_hessian
  bool pending_ = false;
};

/// Does nothing unless |frame_poses| > max_kfs or |frame_states| ≥ max_states. With `pending`,
/// returns with the QR still running in it (result.qr_ms 0): call pending->install() before
/// anything reads window.prior. Without, installs the prior itself.
template <typename Scalar>
MarginalizationResult marginalize_window(SlidingWindow<Scalar>& window, const BackendConfig& config,
                                         const MarginalizationInput& input, PendingPrior<Scalar>* pending = nullptr);

}  // namespace vkvio::backend
