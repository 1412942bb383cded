// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/vision_linearizer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "vkvio/backend/reprojection.hpp"

namespace vkvio::backend {
namespace {

/// Landmarks per task at least: a landmark costs a few µs, and a window holds ~200-400, so 16 left
/// a 16-core machine with 12-25 tasks of uneven size (the per-landmark results, and so the sums,
/// do not depend on it).
constexpr std::size_t kLandmarkGrain = 4;

template <typename Scalar>
struct ObsRows {
  int host_slot = -1;
  int target_slot = -1;
  ReprojectionJacobians<Scalar> jac;
  Eigen::Matrix<Scalar, 2, 1> r;
};

/// Every camera of every window frame at its linearisation point and current estimate, computed
/// once per pass instead of once per observation.
template <typename Scalar>
class PoseCache {
 public:
  explicit PoseCache(const SlidingWindow<Scalar>& window) : num_cams_(static_cast<int>(window.cameras.size())) {
    const auto add = [&](int64_t t_ns) {
      SE3<Scalar> lin;
      SE3<Scalar> cur;
      bool linearized = false;
      window.pose_of(t_ns, &lin, &cur, &linearized);
      t_ns_.push_back(t_ns);
      linearized_.push_back(linearized);
      for (int c = 0; c < num_cams_; ++c) {
        lin_.push_back(CameraPose<Scalar>::make(lin, window.T_i_c[c]));
        current_.push_back(CameraPose<Scalar>::make(cur, window.T_i_c[c]));
      }
    };
    std::vector<int64_t> times;
    for (const auto& [t_ns, pose] : window.frame_poses) times.push_back(t_ns);
    for (const auto& [t_ns, state] : window.frame_states) times.push_back(t_ns);
    std::sort(times.begin(), times.end());
    for (const int64_t t : times) add(t);
  }
  /// Index of the frame, or −1 when it is not in the window.
  [[nodiscard]] int find(int64_t t_ns) const {
    const auto it = std::lower_bound(t_ns_.begin(), t_ns_.end(), t_ns);
    return it != t_ns_.end() && *it == t_ns ? static_cast<int>(it - t_ns_.begin()) : -1;
  }
  [[nodiscard]] const CameraPose<Scalar>& lin(int frame, int cam) const { return lin_[frame * num_cams_ + cam]; }
  [[nodiscard]] const CameraPose<Scalar>& current(int frame, int cam) const {
    return current_[frame * num_cams_ + cam];
  }
  [[nodiscard]] bool linearized(int frame) const { return linearized_[frame]; }

 private:
  int num_cams_;
  std::vector<int64_t> t_ns_;
  std::vector<bool> linearized_;
  std::vector<CameraPose<Scalar>> lin_;
  std::vector<CameraPose<Scalar>> current_;
};

template <typename Scalar>
double robust_cost(const SlidingWindow<Scalar>& window, const Eigen::Matrix<Scalar, 2, 1>& r, Scalar* weight_out) {
  const Scalar norm = r.norm();
  const Scalar w = huber_weight(norm, window.obs_huber_thresh_px);
  if (weight_out != nullptr) *weight_out = w;
  const double sigma = window.obs_std_dev_px;
  return 0.5 * double((Scalar(2) - w) * w) * double(r.squaredNorm()) / (sigma * sigma);
}

template <typename Scalar>
double linearize_one(const SlidingWindow<Scalar>& window, const PoseCache<Scalar>& poses, const VariableOrder& order,
                     const Landmark<Scalar>& lm, LandmarkBlock<Scalar>& block) {
  // Scratch reused by every landmark this thread linearises (no allocation per landmark).
  thread_local std::vector<ObsRows<Scalar>> rows;
  thread_local std::vector<int> pose_offsets;
  thread_local std::vector<int64_t> slot_frames;
  rows.clear();
  pose_offsets.clear();
  slot_frames.clear();
  const int host = poses.find(lm.host.t_ns);
  if (host < 0 || order.find(lm.host.t_ns) == nullptr) {
    block.reset(pose_offsets, 0);
    return 0;
  }
  const auto slot_for = [&](int64_t t_ns) {
    for (std::size_t i = 0; i < slot_frames.size(); ++i) {
      if (slot_frames[i] == t_ns) return static_cast<int>(i);
    }
    slot_frames.push_back(t_ns);
    pose_offsets.push_back(order.find(t_ns)->offset);
    return static_cast<int>(slot_frames.size()) - 1;
  };
  const CameraPose<Scalar>& host_lin = poses.lin(host, lm.host.cam);
  const CameraPose<Scalar>& host_cur = poses.current(host, lm.host.cam);
  const Scalar inv_sigma = Scalar(1) / window.obs_std_dev_px;

  double cost = 0;
  for (const auto& [where, z] : lm.obs) {
    if (order.find(where.t_ns) == nullptr) continue;
    const int target = poses.find(where.t_ns);
    const camera::CameraModel<Scalar>& cam = window.cameras[where.cam];
    ObsRows<Scalar> o;
    // First-estimate Jacobians; the residual moves with the current estimate.
    if (!reprojection_residual(host_lin, poses.lin(target, where.cam), cam, lm.u, lm.inverse_distance, z, o.r,
                               &o.jac)) {
      continue;
    }
    if (poses.linearized(host) || poses.linearized(target)) {
      if (!reprojection_residual(host_cur, poses.current(target, where.cam), cam, lm.u, lm.inverse_distance, z, o.r)) {
        continue;
      }
    }
    Scalar w;
    cost += robust_cost(window, o.r, &w);
    const Scalar scale = std::sqrt(w) * inv_sigma;
    o.r *= scale;
    o.jac.d_r_d_host *= scale;
    o.jac.d_r_d_target *= scale;
    o.jac.d_r_d_landmark *= scale;
    if (where.t_ns != lm.host.t_ns) {
      o.host_slot = slot_for(lm.host.t_ns);
      o.target_slot = slot_for(where.t_ns);
    }
    rows.push_back(o);
  }

  block.reset(pose_offsets, 2 * static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    block.set_observation_rows(2 * static_cast<int>(i), rows[i].host_slot, rows[i].jac.d_r_d_host, rows[i].target_slot,
                               rows[i].jac.d_r_d_target, rows[i].jac.d_r_d_landmark, rows[i].r);
  }
  block.eliminate_landmark();
  return cost;
}

template <typename Scalar>
double cost_one(const SlidingWindow<Scalar>& window, const PoseCache<Scalar>& poses, const Landmark<Scalar>& lm) {
  const int host = poses.find(lm.host.t_ns);
  if (host < 0) return 0;
  const CameraPose<Scalar>& host_cur = poses.current(host, lm.host.cam);
  double cost = 0;
  for (const auto& [where, z] : lm.obs) {
    const int target = poses.find(where.t_ns);
    if (target < 0) continue;
    Eigen::Matrix<Scalar, 2, 1> r;
    if (!reprojection_residual(host_cur, poses.current(target, where.cam), window.cameras[where.cam], lm.u,
                               lm.inverse_distance, z, r)) {
      continue;
    }
    cost += robust_cost<Scalar>(window, r, nullptr);
  }
  return cost;
}

/// Runs per_landmark(i) for every i < n in the pass's chunks on the arena's threads, then the
/// pass's reduction on the threads that find no chunk left (the one region of an LM iteration).
template <typename Scalar, typename PerLandmark>
void run_landmark_pass(StreamingReduction<Scalar>& pass, const PerLandmark& per_landmark) {
  run_on_arena_threads([&] {
    std::size_t first = 0;
    std::size_t last = 0;
    while (pass.claim_chunk(&first, &last)) {
      try {
        for (std::size_t i = first; i != last; ++i) per_landmark(i);
      } catch (...) {
        pass.abort();  // the pair tasks would wait for this chunk forever
        throw;
      }
      pass.chunk_done(first);
    }
    pass.reduce();
  });
}

}  // namespace

template <typename Scalar>
double linearize_landmarks(const SlidingWindow<Scalar>& window, const VariableOrder& order,
                           const std::vector<KeypointId>& ids, std::vector<LandmarkBlock<Scalar>>& blocks_out,
                           ReductionPlan* plan, StreamingReduction<Scalar>* pass) {
  const PoseCache<Scalar> poses(window);
  blocks_out.resize(ids.size());
  std::vector<double> costs(ids.size(), 0.0);
  StreamingReduction<Scalar> own_pass;
  if (pass == nullptr) {
    own_pass.begin(ids.size(), nullptr, nullptr, nullptr, nullptr);
    pass = &own_pass;
  }
  run_landmark_pass(*pass, [&](std::size_t i) {
    costs[i] = linearize_one(window, poses, order, window.landmarks.at(ids[i]), blocks_out[i]);
    if (plan != nullptr) plan->record(i, blocks_out[i]);
  });
  double total = 0;
  for (const double c : costs) total += c;
  return total;
}

template <typename Scalar>
double vision_cost(const SlidingWindow<Scalar>& window) {
  const PoseCache<Scalar> poses(window);
  std::vector<const Landmark<Scalar>*> lms;
  lms.reserve(window.landmarks.size());
  for (const auto& [id, lm] : window.landmarks.landmarks()) lms.push_back(&lm);
  std::vector<double> costs(lms.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lms.size(), kLandmarkGrain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        costs[i] = cost_one(window, poses, *lms[i]);
                    });
  double total = 0;
  for (const double c : costs) total += c;
  return total;
}

template <typename Scalar>
double update_landmarks_and_cost(const SlidingWindow<Scalar>& window, const std::vector<Landmark<Scalar>*>& landmarks,
                                 const std::vector<LandmarkBlock<Scalar>>& blocks,
                                 const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& delta,
                                 std::vector<Scalar>& q1_decrease, std::vector<Eigen::Matrix<Scalar, 3, 1>>& saved,
                                 std::vector<double>& costs, StreamingReduction<Scalar>& pass,
                                 const NextLinearization<Scalar>* next) {
  const PoseCache<Scalar> poses(window);
  const std::size_t n = landmarks.size();
  q1_decrease.resize(n);
  saved.resize(n);
  costs.resize(n);
  if (next != nullptr) {
    next->blocks->resize(n);
    next->costs->resize(n);
  }
  run_landmark_pass(pass, [&](std::size_t i) {
    Landmark<Scalar>& lm = *landmarks[i];
    saved[i] = Eigen::Matrix<Scalar, 3, 1>(lm.u.x(), lm.u.y(), lm.inverse_distance);
    const Eigen::Matrix<Scalar, 3, 1> dl = blocks[i].back_substitute(delta, &q1_decrease[i]);
    lm.u += dl.template head<2>();
    lm.inverse_distance = std::max(Scalar(0), lm.inverse_distance + dl(2));
    costs[i] = cost_one(window, poses, lm);
    if (next != nullptr) {
      // The poses carry the step already: `poses` is what the next pass would build.
      (*next->costs)[i] = linearize_one(window, poses, *next->order, lm, (*next->blocks)[i]);
      next->plan->record(i, (*next->blocks)[i]);
    }
  });
  double total = 0;
  for (const double c : costs) total += c;
  return total;
}

template double linearize_landmarks(const SlidingWindow<float>&, const VariableOrder&, const std::vector<KeypointId>&,
                                    std::vector<LandmarkBlock<float>>&, ReductionPlan*, StreamingReduction<float>*);
template double linearize_landmarks(const SlidingWindow<double>&, const VariableOrder&, const std::vector<KeypointId>&,
                                    std::vector<LandmarkBlock<double>>&, ReductionPlan*, StreamingReduction<double>*);
template double vision_cost(const SlidingWindow<float>&);
template double vision_cost(const SlidingWindow<double>&);
template double update_landmarks_and_cost(const SlidingWindow<float>&, const std::vector<Landmark<float>*>&,
                                          const std::vector<LandmarkBlock<float>>&, const Eigen::VectorXf&,
                                          std::vector<float>&, std::vector<Eigen::Vector3f>&, std::vector<double>&,
                                          StreamingReduction<float>&, const NextLinearization<float>*);
template double update_landmarks_and_cost(const SlidingWindow<double>&, const std::vector<Landmark<double>*>&,
                                          const std::vector<LandmarkBlock<double>>&, const Eigen::VectorXd&,
                                          std::vector<double>&, std::vector<Eigen::Vector3d>&, std::vector<double>&,
                                          StreamingReduction<double>&, const NextLinearization<double>*);

}  // namespace vkvio::backend
