// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/pose_spline.hpp"

#include <algorithm>

#include "vkvio/core/error.hpp"

namespace vkvio::sim {

PoseSpline::PoseSpline(int64_t t0_ns, int64_t dt_ns, std::vector<SE3d> control)
    : t0_ns_(t0_ns), dt_ns_(dt_ns), control_(std::move(control)) {
  if (control_.size() < 4) throw make_error("a pose spline needs at least 4 control poses, got {}", control_.size());
  if (dt_ns_ <= 0) throw make_error("a pose spline needs a positive knot spacing, got {} ns", dt_ns_);
  log_increments_.assign(control_.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 1; k < control_.size(); ++k) {
    log_increments_[k] = (control_[k - 1].so3().inverse() * control_[k].so3()).log();
  }
}

SplineState PoseSpline::evaluate(int64_t t_ns) const {
  if (t_ns < begin_ns() || t_ns > end_ns()) {
    throw make_error("time {} ns is outside the trajectory's span [{}, {}] ns", t_ns, begin_ns(), end_ns());
  }
  // Segment k covers [t0 + k·dt, t0 + (k+1)·dt) and blends control poses k-1 .. k+2.
  const int64_t offset = t_ns - t0_ns_;
  std::size_t k = static_cast<std::size_t>(offset / dt_ns_);
  k = std::min(k, control_.size() - 3);
  const double dt = static_cast<double>(dt_ns_) * 1e-9;
  const double u = static_cast<double>(offset - static_cast<int64_t>(k) * dt_ns_) / static_cast<double>(dt_ns_);
  const double u2 = u * u, u3 = u2 * u;

  // Positions: the uniform cubic basis and its derivatives.
  const double b[4] = {(1 - u) * (1 - u) * (1 - u) / 6, (3 * u3 - 6 * u2 + 4) / 6, (-3 * u3 + 3 * u2 + 3 * u + 1) / 6,
                       u3 / 6};
  const double db[4] = {-(1 - u) * (1 - u) / 2, (9 * u2 - 12 * u) / 6, (-9 * u2 + 6 * u + 3) / 6, u2 / 2};
  const double ddb[4] = {(1 - u), (18 * u - 12) / 6, (-18 * u + 6) / 6, u};
  SplineState s;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d& c = control_[k - 1 + static_cast<std::size_t>(j)].translation();
    p += b[j] * c;
    v += db[j] * c;
    a += ddb[j] * c;
  }
  s.v_world = v / dt;
  s.a_world = a / (dt * dt);

  // Rotations: R = R_{k-1} · Π_j Exp(B̃_j(u) d_j), cumulative basis B̃; the body angular velocity
  // follows the product: ω ← Exp(B̃_j d_j)ᵀ ω + B̃_j' d_j.
  const double cb[3] = {(5 + 3 * u - 3 * u2 + u3) / 6, (1 + 3 * u + 3 * u2 - 2 * u3) / 6, u3 / 6};
  const double dcb[3] = {(3 - 6 * u + 3 * u2) / 6, (3 + 6 * u - 6 * u2) / 6, u2 / 2};
  SO3d R = control_[k - 1].so3();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d& d = log_increments_[k + static_cast<std::size_t>(j)];
    const SO3d step = SO3d::exp(cb[j] * d);
    R = R * step;
    omega = step.inverse() * omega + (dcb[j] / dt) * d;
  }
  s.T_world_body = SE3d(R, p);
  s.omega_body = omega;
  return s;
}

}  // namespace vkvio::sim
