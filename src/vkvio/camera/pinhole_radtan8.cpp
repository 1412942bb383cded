// SPDX-License-Identifier: BSD-3-Clause
// Pinhole with OpenCV's rational radial-tangential distortion, 8 coefficients (Monado's
// pinhole-radtan8). EuRoC's radtan4 is this model with k3..k6 = 0. rpmax bounds the radius in the
// z = 1 plane where the polynomial is still invertible.
#include <Eigen/LU>
#include <algorithm>
#include <limits>

#include "vkvio/camera/camera_model_detail.hpp"

namespace vkvio::camera::detail {
namespace {

template <typename Scalar>
struct Radtan8 {
  Scalar k1, k2, p1, p2, k3, k4, k5, k6;

  explicit Radtan8(const typename ModelTypes<Scalar>::VecX& params)
      : k1(params[4]),
        k2(params[5]),
        p1(params[6]),
        p2(params[7]),
        k3(params[8]),
        k4(params[9]),
        k5(params[10]),
        k6(params[11]) {}

  Scalar numerator(Scalar r2) const { return Scalar(1) + r2 * (k1 + r2 * (k2 + r2 * k3)); }
  Scalar denominator(Scalar r2) const { return Scalar(1) + r2 * (k4 + r2 * (k5 + r2 * k6)); }
  Scalar d_numerator(Scalar r2) const { return k1 + r2 * (Scalar(2) * k2 + r2 * Scalar(3) * k3); }
  Scalar d_denominator(Scalar r2) const { return k4 + r2 * (Scalar(2) * k5 + r2 * Scalar(3) * k6); }

  /// Distorts (x', y') in the z = 1 plane; fills d(x'', y'')/d(x', y') when non-null.
  Eigen::Matrix<Scalar, 2, 1> distort(const Eigen::Matrix<Scalar, 2, 1>& m,
                                      Eigen::Matrix<Scalar, 2, 2>* d_out = nullptr) const {
    const Scalar x = m.x(), y = m.y();
    const Scalar r2 = x * x + y * y;
    const Scalar num = numerator(r2), den = denominator(r2);
    const Scalar d = num / den;
    Eigen::Matrix<Scalar, 2, 1> out(x * d + Scalar(2) * p1 * x * y + p2 * (r2 + Scalar(2) * x * x),
                                    y * d + Scalar(2) * p2 * x * y + p1 * (r2 + Scalar(2) * y * y));
    if (d_out != nullptr) {
      const Scalar dd = (d_numerator(r2) * den - num * d_denominator(r2)) / (den * den);  // dd/dr²
      (*d_out)(0, 0) = d + Scalar(2) * x * x * dd + Scalar(2) * p1 * y + Scalar(6) * p2 * x;
      (*d_out)(0, 1) = Scalar(2) * x * y * dd + Scalar(2) * p1 * x + Scalar(2) * p2 * y;
      (*d_out)(1, 0) = Scalar(2) * x * y * dd + Scalar(2) * p2 * y + Scalar(2) * p1 * x;
      (*d_out)(1, 1) = d + Scalar(2) * y * y * dd + Scalar(2) * p2 * x + Scalar(6) * p1 * y;
    }
    return out;
  }
};

template <typename Scalar>
bool within_rpmax(Scalar r2, Scalar rpmax) {
  return rpmax == Scalar(0) || r2 <= rpmax * rpmax;
}

}  // namespace

template <typename Scalar>
bool project_radtan8(const typename ModelTypes<Scalar>::VecX& params, Scalar rpmax,
                     const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,
                     typename ModelTypes<Scalar>::Mat23* d_px_d_p, typename ModelTypes<Scalar>::Mat2X* d_px_d_params) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Radtan8<Scalar> dist(params);
  const Scalar x = p.x(), y = p.y(), z = p.z();
  const Vec2 m(x / z, y / z);
  const Scalar r2 = m.squaredNorm();
  const bool valid = z >= eps_sqrt<Scalar>() && within_rpmax(r2, rpmax);
  Eigen::Matrix<Scalar, 2, 2> d_dist_d_m;
  const Vec2 md = dist.distort(m, d_px_d_p != nullptr ? &d_dist_d_m : nullptr);
  px_out << fx * md.x() + cx, fy * md.y() + cy;
  if (d_px_d_p != nullptr) {
    Eigen::Matrix<Scalar, 2, 3> d_m_d_p;
    d_m_d_p << Scalar(1) / z, Scalar(0), -m.x() / z, Scalar(0), Scalar(1) / z, -m.y() / z;
    *d_px_d_p = Eigen::Matrix<Scalar, 2, 2>(Eigen::Matrix<Scalar, 2, 1>(fx, fy).asDiagonal()) * d_dist_d_m * d_m_d_p;
  }
  if (d_px_d_params != nullptr) {
    auto& J = *d_px_d_params;
    J(0, 0) = md.x();
    J(1, 1) = md.y();
    J(0, 2) = Scalar(1);
    J(1, 3) = Scalar(1);
    const Scalar num = dist.numerator(r2), den = dist.denominator(r2);
    const Scalar r4 = r2 * r2, r6 = r4 * r2;
    // Radial: x'' = x'·num/den; d/dk(1,2,3) = x'·r^(2,4,6)/den, d/dk(4,5,6) = −x'·num·r^(2,4,6)/den².
    const Scalar radial[3] = {r2, r4, r6};
    const int k_num_cols[3] = {4, 5, 8};
    const int k_den_cols[3] = {9, 10, 11};
    for (int i = 0; i < 3; ++i) {
      J(0, k_num_cols[i]) = fx * m.x() * radial[i] / den;
      J(1, k_num_cols[i]) = fy * m.y() * radial[i] / den;
      J(0, k_den_cols[i]) = -fx * m.x() * num * radial[i] / (den * den);
      J(1, k_den_cols[i]) = -fy * m.y() * num * radial[i] / (den * den);
    }
    J(0, 6) = fx * Scalar(2) * m.x() * m.y();
    J(1, 6) = fy * (r2 + Scalar(2) * m.y() * m.y());
    J(0, 7) = fx * (r2 + Scalar(2) * m.x() * m.x());
    J(1, 7) = fy * Scalar(2) * m.x() * m.y();
  }
  return valid;
}

template <typename Scalar>
bool unproject_radtan8(const typename ModelTypes<Scalar>::VecX& params, Scalar rpmax,
                       const typename ModelTypes<Scalar>::Vec2& px, typename ModelTypes<Scalar>::Vec3& b_out,
                       typename ModelTypes<Scalar>::Mat32* d_b_d_px) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat2 = Eigen::Matrix<Scalar, 2, 2>;
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Radtan8<Scalar> dist(params);
  const Vec2 target((px.x() - cx) / fx, (px.y() - cy) / fy);
  // Newton from the distorted point: Basalt makes at most 5 iterations and stops once
  // ‖residual‖ < ε_s, which leaves up to ε_s·f ≈ 5e-3 px of error. We iterate to a residual of
  // 16ε (at most 20 iterations), so the round trip is exact; where Basalt converged the two agree
  // to ε_s. A pixel that does not converge has no preimage within reach of Newton: invalid.
  const Scalar tolerance = Scalar(16) * std::numeric_limits<Scalar>::epsilon() * std::max(Scalar(1), target.norm());
  Vec2 m = target;
  Mat2 J;
  Scalar residual_norm = Scalar(0);
  for (int i = 0; i < 20; ++i) {
    const Vec2 residual = dist.distort(m, &J) - target;
    residual_norm = residual.norm();
    if (residual_norm < tolerance) break;
    m -= J.inverse() * residual;
  }
  const Vec3 v(m.x(), m.y(), Scalar(1));
  b_out = v.normalized();
  const bool valid = m.allFinite() && residual_norm < Scalar(1e3) * tolerance && within_rpmax(m.squaredNorm(), rpmax);
  if (d_b_d_px != nullptr) {
    // Implicit function theorem at the solution: dm/dm'' = (d distort/dm)⁻¹.
    dist.distort(m, &J);
    const Mat2 d_m_d_target = J.inverse();
    Eigen::Matrix<Scalar, 3, 2> d_v_d_px = Eigen::Matrix<Scalar, 3, 2>::Zero();
    d_v_d_px.col(0).template head<2>() = d_m_d_target.col(0) / fx;
    d_v_d_px.col(1).template head<2>() = d_m_d_target.col(1) / fy;
    *d_b_d_px = d_normalized_d_v<Scalar>(v) * d_v_d_px;
  }
  return valid;
}

template <typename Scalar>
Scalar estimate_rpmax_radtan8(const typename ModelTypes<Scalar>::VecX& params) {
  // The radial map f(r) = r·num(r²)/den(r²) folds back where f'(r) = d + 2r²·dd/dr² reaches 0
  // (or the denominator does): beyond, two radii give one pixel and unprojection is ambiguous.
  // Walk r in steps of 0.1 up to 100 (1000 steps), bisect the first sign change, keep 85 % of it.
  const Radtan8<Scalar> dist(params);
  const auto slope = [&](Scalar r) {
    const Scalar r2 = r * r;
    const Scalar num = dist.numerator(r2), den = dist.denominator(r2);
    if (den <= Scalar(0)) return Scalar(-1);
    const Scalar dd = (dist.d_numerator(r2) * den - num * dist.d_denominator(r2)) / (den * den);
    return num / den + Scalar(2) * r2 * dd;
  };
  const Scalar step = Scalar(0.1);
  for (int i = 1; i <= 1000; ++i) {
    Scalar hi = step * Scalar(i);
    if (slope(hi) > Scalar(0)) continue;
    Scalar lo = hi - step;
    for (int j = 0; j < 40; ++j) {
      const Scalar mid = Scalar(0.5) * (lo + hi);
      (slope(mid) > Scalar(0) ? lo : hi) = mid;
    }
    return Scalar(0.85) * lo;
  }
  return Scalar(0);
}

VKVIO_INSTANTIATE_CAMERA_MODEL(radtan8, float)
VKVIO_INSTANTIATE_CAMERA_MODEL(radtan8, double)
template float estimate_rpmax_radtan8<float>(const ModelTypes<float>::VecX&);
template double estimate_rpmax_radtan8<double>(const ModelTypes<double>::VecX&);

}  // namespace vkvio::camera::detail
