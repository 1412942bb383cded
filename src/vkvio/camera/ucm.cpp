// SPDX-License-Identifier: BSD-3-Clause
// Unified camera model in Basalt's α-form (spec C.1): η = αρ + (1−α)z with ρ = ‖p‖, ξ = α/(1−α).
#include "vkvio/camera/camera_model_detail.hpp"

namespace vkvio::camera::detail {

template <typename Scalar>
bool project_ucm(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                 const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,
                 typename ModelTypes<Scalar>::Mat23* d_px_d_p, typename ModelTypes<Scalar>::Mat2X* d_px_d_params) {
  using Vec3 = typename ModelTypes<Scalar>::Vec3;
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3], alpha = params[4];
  const Scalar x = p.x(), y = p.y(), z = p.z();
  const Scalar rho = p.norm();
  const Scalar eta = alpha * rho + (Scalar(1) - alpha) * z;
  const Scalar w = alpha > Scalar(0.5) ? (Scalar(1) - alpha) / alpha : alpha / (Scalar(1) - alpha);
  const bool valid = z > -w * rho;
  px_out << fx * x / eta + cx, fy * y / eta + cy;
  if (d_px_d_p != nullptr) {
    const Vec3 d_eta_d_p = alpha * p / rho + Vec3(Scalar(0), Scalar(0), Scalar(1) - alpha);
    const Scalar inv_eta2 = Scalar(1) / (eta * eta);
    d_px_d_p->row(0) = fx * (Vec3::UnitX() / eta - x * inv_eta2 * d_eta_d_p).transpose();
    d_px_d_p->row(1) = fy * (Vec3::UnitY() / eta - y * inv_eta2 * d_eta_d_p).transpose();
  }
  if (d_px_d_params != nullptr) {
    auto& J = *d_px_d_params;
    J(0, 0) = x / eta;
    J(1, 1) = y / eta;
    J(0, 2) = Scalar(1);
    J(1, 3) = Scalar(1);
    const Scalar d_eta_d_alpha = rho - z;
    J(0, 4) = -fx * x / (eta * eta) * d_eta_d_alpha;
    J(1, 4) = -fy * y / (eta * eta) * d_eta_d_alpha;
  }
  return valid;
}

template <typename Scalar>
bool unproject_ucm(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                   const typename ModelTypes<Scalar>::Vec2& px, typename ModelTypes<Scalar>::Vec3& b_out,
                   typename ModelTypes<Scalar>::Mat32* d_b_d_px) {
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3], alpha = params[4];
  const Scalar one_minus_alpha = Scalar(1) - alpha;
  const Scalar nx = (px.x() - cx) / fx;
  const Scalar ny = (px.y() - cy) / fy;
  // The image circle bound applies to the unscaled n = ((u−cx)/fx, (v−cy)/fy): it is exactly where
  // 1 + (1−ξ²)‖m‖² below turns negative (m = (1−α)n). Bounding ‖m‖² instead would let a band of
  // pixels through whose bearing is NaN.
  const bool valid = !(alpha > Scalar(0.5) && nx * nx + ny * ny >= Scalar(1) / (Scalar(2) * alpha - Scalar(1)));
  const Scalar mx = one_minus_alpha * nx;
  const Scalar my = one_minus_alpha * ny;
  const Scalar r2 = mx * mx + my * my;
  const Scalar xi = alpha / one_minus_alpha;
  const Scalar s = std::sqrt(Scalar(1) + (Scalar(1) - xi * xi) * r2);
  const Scalar k = (xi + s) / (Scalar(1) + r2);
  b_out << k * mx, k * my, k - xi;
  if (d_b_d_px != nullptr) {
    // k(r²): dk/dr² = [(1−ξ²)/(2s)·(1+r²) − (ξ + s)] / (1+r²)²
    const Scalar d_k_d_r2 = ((Scalar(1) - xi * xi) / (Scalar(2) * s) * (Scalar(1) + r2) - (xi + s)) /
                            ((Scalar(1) + r2) * (Scalar(1) + r2));
    const Scalar dkx = d_k_d_r2 * Scalar(2) * mx;
    const Scalar dky = d_k_d_r2 * Scalar(2) * my;
    const Scalar dmx = one_minus_alpha / fx;
    const Scalar dmy = one_minus_alpha / fy;
    *d_b_d_px << (k + mx * dkx) * dmx, mx * dky * dmy,  //
        my * dkx * dmx, (k + my * dky) * dmy,             //
        dkx * dmx, dky * dmy;
  }
  return valid;
}

VKVIO_INSTANTIATE_CAMERA_MODEL(ucm, float)
VKVIO_INSTANTIATE_CAMERA_MODEL(ucm, double)

}  // namespace vkvio::camera::detail
