// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/window_marginalizer.hpp"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <vector>

#include "vkvio/backend/keyframe_policy.hpp"
#include "vkvio/backend/vision_linearizer.hpp"
#include "vkvio/backend/window_optimizer.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::backend {
namespace {

template <typename Scalar>
using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace

template <typename Scalar>
PendingPrior<Scalar>::~PendingPrior() noexcept {
  // Pending here only after an exception left the frame unfinished; the task must end before its
  // buffers do, and what it throws then has no one to go to.
  if (!pending_) return;
  try {
    task_.wait();
  } catch (...) {
  }
}

template <typename Scalar>
void PendingPrior<Scalar>::start(MatX stacked, std::vector<int> marg_cols, std::vector<int> keep_cols,
                                 bool with_hessian) {
  VKVIO_ENSURE(!pending_, "a marginalisation's QR is still pending");
  stacked_ = std::move(stacked);
  marg_cols_ = std::move(marg_cols);
  keep_cols_ = std::move(keep_cols);
  pending_ = true;
  hessian_ = MatX();
  task_.run([this, with_hessian] {
    // Isolated: while the QR waits for its own reflection chunks (parallel_for), the thread running
    // it must not pick up other work, such as a task that calls install() and waits for this very
    // task: beneath that wait the QR could never finish (a deadlock seen on a 16-core host; tested
    // by PendingPriorTest.InstallFromATaskBesideTheQrFinishes).
    tbb::this_task_arena::isolate([&] {
      prior_ = marginalize_sqrt<Scalar>(stacked_, marg_cols_, keep_cols_);
      // The same product as prepare_prior_hessian(): J does not change at install() (only r does).
      if (with_hessian) hessian_.noalias() = prior_.J.transpose() * prior_.J;
    });
    // Freed as soon as it has served, as when it was marginalize_window()'s local: kept, it moved
    // the landmark blocks' reallocations elsewhere in the heap, and their linearisation took
    // ~1.5 % more CPU on one thread.
    stacked_ = MatX();
  });
}

template <typename Scalar>
bool PendingPrior<Scalar>::install(SlidingWindow<Scalar>& window, double* wait_ms, double* update_ms, MatX* hessian) {
  if (!pending_) return false;
  Stopwatch phase;
  pending_ = false;
  task_.wait();
  *wait_ms += phase.elapsed_ms();
  phase.reset();
  // 6. Re-express the prior around the linearisation points: r ← r − J δ.
  window.prior = std::move(prior_);
  VKVIO_ENSURE(window.prior.J.cols() == window.prior_dim(), "new prior has {} columns, window expects {}",
               window.prior.J.cols(), window.prior_dim());
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> delta(window.prior_dim());
  int offset = 0;
  for (const auto& [t_ns, pose] : window.frame_poses) {
    delta.template segment<6>(offset) = pose.delta;
    offset += 6;
  }
  delta.template segment<15>(offset) = window.frame_states.begin()->second.delta;
  window.prior.r -= window.prior.J * delta;
  if (hessian != nullptr) *hessian = std::move(hessian_);
  *update_ms += phase.elapsed_ms();
  return true;
}

template <typename Scalar>
MarginalizationResult marginalize_window(SlidingWindow<Scalar>& window, const BackendConfig& config,
                                         const MarginalizationInput& input, PendingPrior<Scalar>* pending) {
  MarginalizationResult result;
  const int num_states = static_cast<int>(window.frame_states.size());
  if (!(static_cast<int>(window.frame_poses.size()) > config.max_kfs || num_states >= config.max_states)) return result;

  // 1. The state at index states_to_remove anchors the new prior; all older states go.
  const int states_to_remove = std::max(0, num_states - config.max_states + 1);
  if (states_to_remove == 0 || states_to_remove >= num_states) return result;
  const int64_t anchor_t = std::next(window.frame_states.begin(), states_to_remove)->first;

  std::set<int64_t> states_marg_all;       // whole state marginalised
  std::set<int64_t> states_marg_vel_bias;  // keyframe: pose kept, velocity and biases marginalised
  for (const auto& [t_ns, state] : window.frame_states) {
    if (t_ns >= anchor_t) break;
    (window.kf_ids.count(t_ns) != 0 ? states_marg_vel_bias : states_marg_all).insert(t_ns);
  }

  // 2. Surplus keyframes, only when a keyframe is turning into a pose now.
  std::set<int64_t> poses_marg;
  if (window.kf_ids.size() > static_cast<std::size_t>(config.max_kfs) && !states_marg_vel_bias.empty()) {
    KeyframeMarginalizationInput kin;
    kin.kf_ids = window.kf_ids;
    for (const auto& [t_ns, pose] : window.frame_poses) kin.removable.insert(t_ns);
    kin.removable.insert(states_marg_vel_bias.begin(), states_marg_vel_bias.end());
    for (const int64_t kf : window.kf_ids) {
      SE3<Scalar> T;
      window.pose_of(kf, nullptr, &T);
      kin.positions[kf] = T.translation().template cast<double>();
    }
    kin.num_points_connected = input.num_points_connected;
    kin.num_points_kf = input.num_points_kf;
    kin.max_kfs = config.max_kfs;
    kin.kf_marg_feature_ratio = config.kf_marg_feature_ratio;
    for (const int64_t kf : select_keyframes_to_marginalize(kin)) {
      if (states_marg_vel_bias.erase(kf) != 0) {
        states_marg_all.insert(kf);
      } else {
        poses_marg.insert(kf);
      }
      result.keyframes_removed.insert(kf);
    }
  }

  // 3. The linear system over all poses and the states up to the anchor.
  const VariableOrder order = make_variable_order(window, anchor_t);
  const int n = order.total;

  std::vector<KeypointId> lm_ids;
  for (const auto& [id, lm] : window.landmarks.landmarks()) {
    const bool host_removed = result.keyframes_removed.count(lm.host.t_ns) != 0;
    const bool lost = config.marg_lost_landmarks && input.lost_landmarks.count(id) != 0;
    if (host_removed || lost) lm_ids.push_back(id);
  }
  result.num_landmarks = static_cast<int>(lm_ids.size());
  result.landmarks_removed = lm_ids;
  Stopwatch phase;
  std::vector<LandmarkBlock<Scalar>> blocks;
  linearize_landmarks(window, order, lm_ids, blocks);
  result.linearize_ms = phase.elapsed_ms();
  phase.reset();

  int rows = window.prior.J.rows();
  for (const LandmarkBlock<Scalar>& block : blocks) rows += block.num_pose_cols() > 0 ? block.num_reduced_rows() : 0;
  std::vector<std::pair<int64_t, int64_t>> imu_pairs;
  for (auto it = window.frame_states.begin(); it != window.frame_states.end(); ++it) {
    const auto next = std::next(it);
    if (next == window.frame_states.end() || next->first > anchor_t) break;
    imu_pairs.emplace_back(it->first, next->first);
    rows += 15;
  }

  MatX<Scalar> stacked = MatX<Scalar>::Zero(rows, n + 1);
  int row = 0;
  for (const LandmarkBlock<Scalar>& block : blocks) {
    if (block.num_pose_cols() == 0 || block.num_reduced_rows() == 0) continue;
    block.copy_reduced_rows(stacked, row, n);
    row += block.num_reduced_rows();
  }
  for (const auto& [t0, t1] : imu_pairs) {
    const ImuFactor& f = window.imu_factors.at(t0);
    const ImuBlockLinearization<Scalar> imu =
        linearize_imu_block(f.preint, f.sqrt_info, window.frame_states.at(t0), window.frame_states.at(t1),
                            window.gravity_world, window.bias_walk);
    stacked.block(row, order.slots.at(t0).offset, 15, 15) = imu.J.template leftCols<15>();
    stacked.block(row, order.slots.at(t1).offset, 15, 15) = imu.J.template rightCols<15>();
    stacked.col(n).segment(row, 15) = imu.r;
    row += 15;
  }
  {
    const int np = window.prior_dim();
    const int m = static_cast<int>(window.prior.J.rows());
    stacked.block(row, 0, m, np) = window.prior.J;
    stacked.col(n).segment(row, m) = prior_residual(window);
    row += m;
  }
  VKVIO_ENSURE(row == rows, "stacked {} rows, expected {}", row, rows);

  // 4. Marginalised columns first; kept: remaining poses ascending, then the anchor state.
  std::vector<int> marg_cols;
  std::vector<int> keep_cols;
  const auto push_range = [](std::vector<int>& v, int first, int count) {
    for (int i = 0; i < count; ++i) v.push_back(first + i);
  };
  for (const auto& [t_ns, slot] : order.slots) {
    if (poses_marg.count(t_ns) != 0 || states_marg_all.count(t_ns) != 0) {
      push_range(marg_cols, slot.offset, slot.size);
    } else if (states_marg_vel_bias.count(t_ns) != 0) {
      push_range(keep_cols, slot.offset, 6);
      push_range(marg_cols, slot.offset + 6, 9);
    } else if (t_ns == anchor_t) {
      push_range(keep_cols, slot.offset, 15);
    } else {
      push_range(keep_cols, slot.offset, 6);  // a keyframe pose that stays
    }
  }
  result.stack_ms = phase.elapsed_ms();
  phase.reset();
  // The QR reads only the stack: it runs as a task beside the window's update (step 5 and the
  // landmarks' removal), which reads nothing it writes, and with `pending` beyond this function
  // too. With one thread the task runs at the first wait.
  PendingPrior<Scalar> own_pending;
  PendingPrior<Scalar>& qr = pending != nullptr ? *pending : own_pending;
  qr.start(std::move(stacked), std::move(marg_cols), std::move(keep_cols), pending != nullptr);

  // 5. Update the window: new poses and anchor are linearised at their current values.
  for (const int64_t t_ns : states_marg_vel_bias) {
    const StateVar<Scalar>& s = window.frame_states.at(t_ns);
    PoseVar<Scalar> pose;
    pose.linearized = true;
    if (s.linearized) {
      pose.T_lin = s.lin.T_world_imu;
      pose.delta = s.delta.template head<6>();
    } else {
      pose.T_lin = s.lin.T_world_imu;
    }
    window.frame_poses[t_ns] = pose;
  }
  for (const int64_t t_ns : states_marg_all) result.frames_removed.insert(t_ns);
  for (const int64_t t_ns : poses_marg) result.frames_removed.insert(t_ns);
  for (auto it = window.frame_states.begin(); it != window.frame_states.end();) {
    if (it->first >= anchor_t) break;
    window.imu_factors.erase(it->first);
    it = window.frame_states.erase(it);
  }
  for (const int64_t t_ns : poses_marg) window.frame_poses.erase(t_ns);
  for (const int64_t kf : result.keyframes_removed) window.kf_ids.erase(kf);
  window.frame_states.at(anchor_t).set_linearized();

  // Landmarks: hosted in removed keyframes, observations in removed frames, lost ones.
  window.landmarks.remove_frames(result.frames_removed, result.keyframes_removed);
  if (config.marg_lost_landmarks) {
    for (const KeypointId id : input.lost_landmarks) window.landmarks.remove(id);
  }
  result.update_ms = phase.elapsed_ms();
  if (pending == nullptr) own_pending.install(window, &result.qr_ms, &result.update_ms);
  result.marginalized = true;
  return result;
}

template class PendingPrior<float>;
template class PendingPrior<double>;
template MarginalizationResult marginalize_window(SlidingWindow<float>&, const BackendConfig&,
                                                  const MarginalizationInput&, PendingPrior<float>*);
template MarginalizationResult marginalize_window(SlidingWindow<double>&, const BackendConfig&,
                                                  const MarginalizationInput&, PendingPrior<double>*);

}  // namespace vkvio::backend
