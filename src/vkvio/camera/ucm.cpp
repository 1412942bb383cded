// SPDX-License-Identifier: BSD-3-Clause
// Unified camera model in Basalt's α-form: η = αρ + (1−α)z with ρ = ‖p‖, ξ = α/(1−α).
#include "vkvio/camera/camera_model_detail.hpp"

namespace vkvio::camera::detail {

template <typename Scalar>
bool project_ucm(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                 const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,
                 typename ModelTypes<Scalar>::Mat23* d_px_d_p, typename ModelTypes<Scalar>::Mat2X* d_px_d_params) {
  using Vec3 = typename ModelTypes<Scalar>::Vec3;
  const Scalar alpha = params[4];
  const Scalar z = p.z();
  const Scalar rho = p.norm();
  const Scalar eta = alpha * rho + (Scalar(1) - alpha) * z;
  const bool valid = z > -alpha_fold_limit(alpha) * rho;
  const Vec3 d_eta_d_p = alpha * p / rho + Vec3(Scalar(0), Scalar(0), Scalar(1) - alpha);
  project_over_eta<Scalar>(params, p, eta, d_eta_d_p, px_out, d_px_d_p);
  if (d_px_d_params != nullptr) d_px_d_params_over_eta<Scalar, 1>(params, p, eta, {rho - z}, *d_px_d_params);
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
    const Scalar d_k_d_r2 =
        ((Scalar(1) - xi * xi) / (Scalar(2) * s) * (Scalar(1) + r2) - (xi + s)) / ((Scalar(1) + r2) * (Scalar(1) + r2));
    const Scalar dkx = d_k_d_r2 * Scalar(2) * mx;
    const Scalar dky = d_k_d_r2 * Scalar(2) * my;
    const Scalar dmx = one_minus_alpha / fx;
    const Scalar dmy = one_minus_alpha / fy;
    *d_b_d_px << (k + mx * dkx) * dmx, mx * dky * dmy,  //
        my * dkx * dmx, (k + my * dky) * dmy,           //
        dkx * dmx, dky * dmy;
  }
  return valid;
}

VKVIO_INSTANTIATE_CAMERA_MODEL(ucm, float)
VKVIO_INSTANTIATE_CAMERA_MODEL(ucm, double)

}  // namespace vkvio::camera::detail
