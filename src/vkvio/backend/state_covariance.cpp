// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/state_covariance.hpp"

#include <Eigen/Cholesky>

#include "vkvio/backend/imu_block.hpp"
#include "vkvio/backend/reduced_system.hpp"
#include "vkvio/backend/stereographic.hpp"
#include "vkvio/backend/vision_linearizer.hpp"
#include "vkvio/backend/window_optimizer.hpp"

namespace vkvio::backend {
namespace {
constexpr double kMaxRotationVariance = 1.0;  ///< rad²: a state whose rotation std exceeds 1 rad is not estimated yet
}  // namespace

template <typename Scalar>
std::optional<Eigen::Matrix<double, 15, 15>> newest_state_covariance(const SlidingWindow<Scalar>& window) {
  using MatX = Eigen::MatrixXd;
  if (window.frame_states.empty()) return std::nullopt;
  const VariableOrder order = make_variable_order(window);
  const int n = order.total;
  std::vector<KeypointId> ids;
  ids.reserve(window.landmarks.size());
  for (const auto& [id, lm] : window.landmarks.landmarks()) ids.push_back(id);
  std::vector<LandmarkBlock<Scalar>> blocks;
  (void)linearize_landmarks(window, order, ids, blocks);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> H_s =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(n, n);
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b_s = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(n);
  add_blocks_to_reduced_system(blocks, H_s, b_s);
  // Accumulated in double: the float estimator's H is ill-conditioned enough (prior weights of
  // 1e8) that inverting it in float loses the small variances.
  MatX H = H_s.template cast<double>();
  for (auto s = window.frame_states.begin(); s != window.frame_states.end(); ++s) {
    const auto next = std::next(s);
    if (next == window.frame_states.end()) break;
    const ImuFactor& f = window.imu_factors.at(s->first);
    const ImuBlockLinearization<Scalar> imu =
        linearize_imu_block(f.preint, f.sqrt_info, s->second, next->second, window.gravity_world, window.bias_walk);
    const Eigen::Matrix<double, 15, 30> J = imu.J.template cast<double>();
    const Eigen::Matrix<double, 30, 30> H_local = J.transpose() * J;
    const int o[2] = {order.slots.at(s->first).offset, order.slots.at(next->first).offset};
    for (int a = 0; a < 2; ++a) {
      for (int c = 0; c < 2; ++c) H.block<15, 15>(o[a], o[c]) += H_local.block<15, 15>(15 * a, 15 * c);
    }
  }
  const int np = window.prior_dim();
  const MatX J_prior = window.prior.J.template cast<double>();
  H.topLeftCorner(np, np) += J_prior.transpose() * J_prior;

  const Eigen::LDLT<MatX> ldlt(H);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::nullopt;
  const int newest = order.slots.at(window.frame_states.rbegin()->first).offset;
  MatX unit = MatX::Zero(n, 15);
  for (int i = 0; i < 15; ++i) unit(newest + i, i) = 1.0;
  const MatX columns = ldlt.solve(unit);
  Eigen::Matrix<double, 15, 15> covariance = columns.middleRows(newest, 15);
  covariance = 0.5 * (covariance + covariance.transpose()).eval();  // exactly symmetric
  if (!covariance.allFinite() || (covariance.diagonal().array() <= 0.0).any()) return std::nullopt;
  // Right after initialisation the window holds one or two states and roll and pitch are not yet
  // determined: the inverse is then numerically meaningless (rotation stds of thousands of rad).
  if ((covariance.diagonal().segment<3>(3).array() > kMaxRotationVariance).any()) return std::nullopt;
  return covariance;
}

template <typename Scalar>
std::vector<Eigen::Vector3d> landmarks_in_world(const SlidingWindow<Scalar>& window) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(window.landmarks.size());
  for (const auto& [id, lm] : window.landmarks.landmarks()) {
    if (!(lm.inverse_distance > Scalar(0))) continue;
    SE3<Scalar> T_w_i;
    if (!window.pose_of(lm.host.t_ns, nullptr, &T_w_i)) continue;
    const SE3<Scalar> T_w_c = T_w_i * window.T_i_c[static_cast<std::size_t>(lm.host.cam)];
    const Eigen::Matrix<Scalar, 3, 1> p_c = stereographic_unproject(lm.u) / lm.inverse_distance;
    const Eigen::Vector3d p_w = (T_w_c * p_c).template cast<double>();
    if (p_w.allFinite()) points.push_back(p_w);
  }
  return points;
}

template std::optional<Eigen::Matrix<double, 15, 15>> newest_state_covariance(const SlidingWindow<float>&);
template std::optional<Eigen::Matrix<double, 15, 15>> newest_state_covariance(const SlidingWindow<double>&);
template std::vector<Eigen::Vector3d> landmarks_in_world(const SlidingWindow<float>&);
template std::vector<Eigen::Vector3d> landmarks_in_world(const SlidingWindow<double>&);

}  // namespace vkvio::backend
