// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/vision_linearizer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "vkvio/backend/reprojection.hpp"

namespace vkvio::backend {
namespace {

template <typename Scalar>
struct ObsRows {
  int host_slot = -1;
  int target_slot = -1;
  ReprojectionJacobians<Scalar> jac;
  Eigen::Matrix<Scalar, 2, 1> r;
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
double linearize_one(const SlidingWindow<Scalar>& window, const VariableOrder& order, const Landmark<Scalar>& lm,
                     LandmarkBlock<Scalar>& block) {
  std::vector<ObsRows<Scalar>> rows;
  std::vector<int> pose_offsets;
  std::map<int64_t, int> slot_of_frame;
  const auto slot_for = [&](int64_t t_ns) {
    const auto [it, inserted] = slot_of_frame.try_emplace(t_ns, static_cast<int>(pose_offsets.size()));
    if (inserted) pose_offsets.push_back(order.find(t_ns)->offset);
    return it->second;
  };

  ObservationGeometry<Scalar> g_lin;
  ObservationGeometry<Scalar> g_cur;
  bool host_linearized = false;
  if (order.find(lm.host.t_ns) == nullptr ||
      !window.pose_of(lm.host.t_ns, &g_lin.T_w_i_host, &g_cur.T_w_i_host, &host_linearized)) {
    block.reset({}, 0);
    return 0;
  }
  g_lin.T_i_c_host = g_cur.T_i_c_host = window.T_i_c[lm.host.cam];
  const Scalar inv_sigma = Scalar(1) / window.obs_std_dev_px;

  double cost = 0;
  for (const auto& [where, z] : lm.obs) {
    if (order.find(where.t_ns) == nullptr) continue;
    bool target_linearized = false;
    window.pose_of(where.t_ns, &g_lin.T_w_i_target, &g_cur.T_w_i_target, &target_linearized);
    g_lin.T_i_c_target = g_cur.T_i_c_target = window.T_i_c[where.cam];
    const camera::CameraModel<Scalar>& cam = window.cameras[where.cam];

    ObsRows<Scalar> o;
    // First-estimate Jacobians; the residual moves with the current estimate (spec B.2).
    if (!reprojection_residual(g_lin, cam, lm.u, lm.inverse_distance, z, o.r, &o.jac)) continue;
    if (host_linearized || target_linearized) {
      if (!reprojection_residual(g_cur, cam, lm.u, lm.inverse_distance, z, o.r)) continue;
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

  block.reset(std::move(pose_offsets), 2 * static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    block.set_observation_rows(2 * static_cast<int>(i), rows[i].host_slot, rows[i].jac.d_r_d_host, rows[i].target_slot,
                               rows[i].jac.d_r_d_target, rows[i].jac.d_r_d_landmark, rows[i].r);
  }
  block.eliminate_landmark();
  return cost;
}

template <typename Scalar>
double cost_one(const SlidingWindow<Scalar>& window, const Landmark<Scalar>& lm) {
  ObservationGeometry<Scalar> g;
  if (!window.pose_of(lm.host.t_ns, nullptr, &g.T_w_i_host)) return 0;
  g.T_i_c_host = window.T_i_c[lm.host.cam];
  double cost = 0;
  for (const auto& [where, z] : lm.obs) {
    if (!window.pose_of(where.t_ns, nullptr, &g.T_w_i_target)) continue;
    g.T_i_c_target = window.T_i_c[where.cam];
    Eigen::Matrix<Scalar, 2, 1> r;
    if (!reprojection_residual(g, window.cameras[where.cam], lm.u, lm.inverse_distance, z, r)) continue;
    cost += robust_cost<Scalar>(window, r, nullptr);
  }
  return cost;
}

}  // namespace

template <typename Scalar>
double linearize_landmarks(const SlidingWindow<Scalar>& window, const VariableOrder& order,
                           const std::vector<KeypointId>& ids, std::vector<LandmarkBlock<Scalar>>& blocks_out) {
  blocks_out.resize(ids.size());
  std::vector<double> costs(ids.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ids.size(), 16), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      costs[i] = linearize_one(window, order, window.landmarks.at(ids[i]), blocks_out[i]);
    }
  });
  double total = 0;
  for (const double c : costs) total += c;
  return total;
}

template <typename Scalar>
double vision_cost(const SlidingWindow<Scalar>& window) {
  std::vector<const Landmark<Scalar>*> lms;
  lms.reserve(window.landmarks.size());
  for (const auto& [id, lm] : window.landmarks.landmarks()) lms.push_back(&lm);
  std::vector<double> costs(lms.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lms.size(), 16), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) costs[i] = cost_one(window, *lms[i]);
  });
  double total = 0;
  for (const double c : costs) total += c;
  return total;
}

template double linearize_landmarks(const SlidingWindow<float>&, const VariableOrder&, const std::vector<KeypointId>&,
                                    std::vector<LandmarkBlock<float>>&);
template double linearize_landmarks(const SlidingWindow<double>&, const VariableOrder&, const std::vector<KeypointId>&,
                                    std::vector<LandmarkBlock<double>>&);
template double vision_cost(const SlidingWindow<float>&);
template double vision_cost(const SlidingWindow<double>&);

}  // namespace vkvio::backend
