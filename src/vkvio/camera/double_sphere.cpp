// SPDX-License-Identifier: BSD-3-Clause
// Double sphere (Usenko et al. 2018): d₁ = ‖p‖, k = ξd₁ + z, d₂ = ‖(x, y, k)‖,
// η = αd₂ + (1−α)k.
#include "vkvio/camera/camera_model_detail.hpp"

namespace vkvio::camera::detail {
namespace {

/// Projection is valid iff z > −w₂‖p‖: beyond, the image folds back on itself.
template <typename Scalar>
Scalar projection_limit_w2(Scalar xi, Scalar alpha) {
  const Scalar w1 = alpha_fold_limit(alpha);
  return (w1 + xi) / std::sqrt(Scalar(2) * w1 * xi + xi * xi + Scalar(1));
}

}  // namespace

template <typename Scalar>
bool project_ds(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,
                typename ModelTypes<Scalar>::Mat23* d_px_d_p, typename ModelTypes<Scalar>::Mat2X* d_px_d_params) {
  using Vec3 = typename ModelTypes<Scalar>::Vec3;
  const Scalar xi = params[4], alpha = params[5];
  const Scalar x = p.x(), y = p.y(), z = p.z();
  const Scalar d1 = p.norm();
  const Scalar k = xi * d1 + z;
  const Scalar d2 = std::sqrt(x * x + y * y + k * k);
  const Scalar eta = alpha * d2 + (Scalar(1) - alpha) * k;
  const bool valid = z > -projection_limit_w2(xi, alpha) * d1;
  Vec3 d_eta_d_p = Vec3::Zero();
  if (d_px_d_p != nullptr) {
    const Vec3 d_k_d_p = xi * p / d1 + Vec3::UnitZ();
    const Vec3 d_d2_d_p = (Vec3(x, y, Scalar(0)) + k * d_k_d_p) / d2;
    d_eta_d_p = alpha * d_d2_d_p + (Scalar(1) - alpha) * d_k_d_p;
  }
  project_over_eta<Scalar>(params, p, eta, d_eta_d_p, px_out, d_px_d_p);
  if (d_px_d_params != nullptr) {
    const Scalar d_eta_d_xi = alpha * k * d1 / d2 + (Scalar(1) - alpha) * d1;
    const Scalar d_eta_d_alpha = d2 - k;
    d_px_d_params_over_eta<Scalar, 2>(params, p, eta, {d_eta_d_xi, d_eta_d_alpha}, *d_px_d_params);
  }
  return valid;
}

template <typename Scalar>
bool unproject_ds(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                  const typename ModelTypes<Scalar>::Vec2& px, typename ModelTypes<Scalar>::Vec3& b_out,
                  typename ModelTypes<Scalar>::Mat32* d_b_d_px) {
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Scalar xi = params[4], alpha = params[5];
  const Scalar mx = (px.x() - cx) / fx;
  const Scalar my = (px.y() - cy) / fy;
  const Scalar r2 = mx * mx + my * my;
  const Scalar gamma = Scalar(2) * alpha - Scalar(1);
  bool valid = !(alpha > Scalar(0.5) && r2 >= Scalar(1) / gamma);
  const Scalar s = std::sqrt(Scalar(1) - gamma * r2);
  const Scalar mz_num = Scalar(1) - alpha * alpha * r2;
  const Scalar mz_den = alpha * s + Scalar(1) - alpha;
  const Scalar mz = mz_num / mz_den;
  const Scalar q = std::sqrt(mz * mz + (Scalar(1) - xi * xi) * r2);
  const Scalar a = mz * mz + r2;
  const Scalar k = (mz * xi + q) / a;
  b_out << k * mx, k * my, k * mz - xi;
  // Spec C.1's unprojection bound is the square root's domain; pixels just inside it (far outside
  // any real image: EuRoC y < −600 px) give rays beyond the projection's fold, which project to a
  // different pixel. Such a ray is not this pixel's: invalid, so a valid unprojection round-trips.
  valid = valid && b_out.z() > -projection_limit_w2(xi, alpha) * b_out.norm();
  if (d_b_d_px != nullptr) {
    // Everything depends on m only through r², except the leading mx, my factors.
    const Scalar d_mz = (-alpha * alpha * mz_den - mz_num * (-alpha * gamma / (Scalar(2) * s))) / (mz_den * mz_den);
    const Scalar d_q = (Scalar(2) * mz * d_mz + Scalar(1) - xi * xi) / (Scalar(2) * q);
    const Scalar d_a = Scalar(2) * mz * d_mz + Scalar(1);
    const Scalar d_k = ((xi * d_mz + d_q) * a - (mz * xi + q) * d_a) / (a * a);
    const Scalar dkx = d_k * Scalar(2) * mx, dky = d_k * Scalar(2) * my;
    const Scalar d_kmz = d_k * mz + k * d_mz;
    *d_b_d_px << (k + mx * dkx) / fx, mx * dky / fy,  //
        my * dkx / fx, (k + my * dky) / fy,           //
        d_kmz * Scalar(2) * mx / fx, d_kmz * Scalar(2) * my / fy;
  }
  return valid;
}

VKVIO_INSTANTIATE_CAMERA_MODEL(ds, float)
VKVIO_INSTANTIATE_CAMERA_MODEL(ds, double)

}  // namespace vkvio::camera::detail
