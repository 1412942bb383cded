// SPDX-License-Identifier: BSD-3-Clause
// Extended unified camera model: ρ = sqrt(β(x²+y²) + z²), η = αρ + (1−α)z.
#include "vkvio/camera/camera_model_detail.hpp"

namespace vkvio::camera::detail {

template <typename Scalar>
bool project_eucm(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                  const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,
                  typename ModelTypes<Scalar>::Mat23* d_px_d_p, typename ModelTypes<Scalar>::Mat2X* d_px_d_params) {
  using Vec3 = typename ModelTypes<Scalar>::Vec3;
  const Scalar alpha = params[4], beta = params[5];
  const Scalar x = p.x(), y = p.y(), z = p.z();
  const Scalar r2 = x * x + y * y;
  const Scalar rho = std::sqrt(beta * r2 + z * z);
  const Scalar eta = alpha * rho + (Scalar(1) - alpha) * z;
  const bool valid = z > -alpha_fold_limit(alpha) * rho;
  const Vec3 d_eta_d_p = alpha * Vec3(beta * x, beta * y, z) / rho + Vec3(Scalar(0), Scalar(0), Scalar(1) - alpha);
  project_over_eta<Scalar>(params, p, eta, d_eta_d_p, px_out, d_px_d_p);
  if (d_px_d_params != nullptr) {
    const Scalar d_eta_d_alpha = rho - z;
    const Scalar d_eta_d_beta = alpha * r2 / (Scalar(2) * rho);
    d_px_d_params_over_eta<Scalar, 2>(params, p, eta, {d_eta_d_alpha, d_eta_d_beta}, *d_px_d_params);
  }
  return valid;
}

template <typename Scalar>
bool unproject_eucm(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                    const typename ModelTypes<Scalar>::Vec2& px, typename ModelTypes<Scalar>::Vec3& b_out,
                    typename ModelTypes<Scalar>::Mat32* d_b_d_px) {
  using Vec3 = typename ModelTypes<Scalar>::Vec3;
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Scalar alpha = params[4], beta = params[5];
  const Scalar mx = (px.x() - cx) / fx;
  const Scalar my = (px.y() - cy) / fy;
  const Scalar r2 = mx * mx + my * my;
  const Scalar gamma = (Scalar(2) * alpha - Scalar(1)) * beta;
  const bool valid = !(alpha > Scalar(0.5) && r2 >= Scalar(1) / gamma);
  const Scalar s = std::sqrt(Scalar(1) - gamma * r2);
  const Scalar num = Scalar(1) - alpha * alpha * beta * r2;
  const Scalar den = alpha * s + Scalar(1) - alpha;
  const Scalar k = num / den;
  const Vec3 v(mx, my, k);
  b_out = v.normalized();
  if (d_b_d_px != nullptr) {
    const Scalar d_num = -alpha * alpha * beta;
    const Scalar d_den = -alpha * gamma / (Scalar(2) * s);
    const Scalar d_k_d_r2 = (d_num * den - num * d_den) / (den * den);
    Eigen::Matrix<Scalar, 3, 2> d_v_d_m;
    d_v_d_m << Scalar(1), Scalar(0), Scalar(0), Scalar(1), d_k_d_r2 * Scalar(2) * mx, d_k_d_r2 * Scalar(2) * my;
    *d_b_d_px = d_normalized_d_v<Scalar>(v) * d_v_d_m;
    d_b_d_px->col(0) /= fx;
    d_b_d_px->col(1) /= fy;
  }
  return valid;
}

VKVIO_INSTANTIATE_CAMERA_MODEL(eucm, float)
VKVIO_INSTANTIATE_CAMERA_MODEL(eucm, double)

}  // namespace vkvio::camera::detail
