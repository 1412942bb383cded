// SPDX-License-Identifier: BSD-3-Clause
// Internal to camera/: the per-model functions that CameraModel dispatches to. Every model has the
// same signature so the dispatch is a switch; each is defined and instantiated (float, double) in
// its own .cpp.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>

namespace vkvio::camera::detail {

/// Sophus' epsilonSqrt, the validity threshold of Basalt's models: sqrt(1e-5) in float,
/// 1e-5 in double.
template <typename Scalar>
inline Scalar eps_sqrt() {
  if constexpr (sizeof(Scalar) == sizeof(float)) {
    return static_cast<Scalar>(3.16227766e-3);
  } else {
    return Scalar(1e-5);
  }
}

template <typename Scalar>
struct ModelTypes {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Mat23 = Eigen::Matrix<Scalar, 2, 3>;
  using Mat32 = Eigen::Matrix<Scalar, 3, 2>;
  using Mat2X = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
};

/// d(v/‖v‖)/dv = (I − b bᵀ)/‖v‖ with b = v/‖v‖.
template <typename Scalar>
inline Eigen::Matrix<Scalar, 3, 3> d_normalized_d_v(const Eigen::Matrix<Scalar, 3, 1>& v) {
  const Scalar n = v.norm();
  const Eigen::Matrix<Scalar, 3, 1> b = v / n;
  return (Eigen::Matrix<Scalar, 3, 3>::Identity() - b * b.transpose()) / n;
}

/// The α-form fold limit of UCM, EUCM and double sphere: a point projects validly iff
/// z > −w·ρ, with w = (1−α)/α for α > 0.5 and α/(1−α) otherwise (ρ is the model's radius term).
template <typename Scalar>
inline Scalar alpha_fold_limit(Scalar alpha) {
  return alpha > Scalar(0.5) ? (Scalar(1) - alpha) / alpha : alpha / (Scalar(1) - alpha);
}

/// The projections u = fx·x/η + cx, v = fy·y/η + cy that UCM, EUCM and double sphere share (they
/// differ only in η): the pixel, and its Jacobian by the chain rule through η given ∂η/∂p.
template <typename Scalar>
inline void project_over_eta(const typename ModelTypes<Scalar>::VecX& params,
                             const typename ModelTypes<Scalar>::Vec3& p, Scalar eta,
                             const typename ModelTypes<Scalar>::Vec3& d_eta_d_p,
                             typename ModelTypes<Scalar>::Vec2& px_out, typename ModelTypes<Scalar>::Mat23* d_px_d_p) {
  using Vec3 = typename ModelTypes<Scalar>::Vec3;
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  px_out << fx * p.x() / eta + cx, fy * p.y() / eta + cy;
  if (d_px_d_p != nullptr) {
    const Scalar inv_eta2 = Scalar(1) / (eta * eta);
    d_px_d_p->row(0) = fx * (Vec3::UnitX() / eta - p.x() * inv_eta2 * d_eta_d_p).transpose();
    d_px_d_p->row(1) = fy * (Vec3::UnitY() / eta - p.y() * inv_eta2 * d_eta_d_p).transpose();
  }
}

/// The intrinsics Jacobian of project_over_eta: columns fx, fy, cx, cy, then column 4 + i for the
/// model parameter whose ∂η/∂param is d_eta_d_model[i].
template <typename Scalar, std::size_t N>
inline void d_px_d_params_over_eta(const typename ModelTypes<Scalar>::VecX& params,
                                   const typename ModelTypes<Scalar>::Vec3& p, Scalar eta,
                                   const std::array<Scalar, N>& d_eta_d_model, typename ModelTypes<Scalar>::Mat2X& J) {
  const Scalar fx = params[0], fy = params[1];
  const Scalar inv_eta2 = Scalar(1) / (eta * eta);
  J(0, 0) = p.x() / eta;
  J(1, 1) = p.y() / eta;
  J(0, 2) = Scalar(1);
  J(1, 3) = Scalar(1);
  for (std::size_t i = 0; i < N; ++i) {
    J(0, static_cast<Eigen::Index>(4 + i)) = -fx * p.x() * inv_eta2 * d_eta_d_model[i];
    J(1, static_cast<Eigen::Index>(4 + i)) = -fy * p.y() * inv_eta2 * d_eta_d_model[i];
  }
}

#define VKVIO_DECLARE_CAMERA_MODEL(name)                                                                       \
  template <typename Scalar>                                                                                   \
  bool project_##name(const typename ModelTypes<Scalar>::VecX& params, Scalar rpmax,                           \
                      const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,   \
                      typename ModelTypes<Scalar>::Mat23* d_px_d_p,                                            \
                      typename ModelTypes<Scalar>::Mat2X* d_px_d_params);                                      \
  template <typename Scalar>                                                                                   \
  bool unproject_##name(const typename ModelTypes<Scalar>::VecX& params, Scalar rpmax,                         \
                        const typename ModelTypes<Scalar>::Vec2& px, typename ModelTypes<Scalar>::Vec3& b_out, \
                        typename ModelTypes<Scalar>::Mat32* d_b_d_px);

VKVIO_DECLARE_CAMERA_MODEL(pinhole)
VKVIO_DECLARE_CAMERA_MODEL(radtan8)
VKVIO_DECLARE_CAMERA_MODEL(kb4)
VKVIO_DECLARE_CAMERA_MODEL(ds)
VKVIO_DECLARE_CAMERA_MODEL(eucm)
VKVIO_DECLARE_CAMERA_MODEL(ucm)
#undef VKVIO_DECLARE_CAMERA_MODEL

#define VKVIO_INSTANTIATE_CAMERA_MODEL(name, Scalar)                                                               \
  template bool project_##name<Scalar>(const ModelTypes<Scalar>::VecX&, Scalar, const ModelTypes<Scalar>::Vec3&,   \
                                       ModelTypes<Scalar>::Vec2&, ModelTypes<Scalar>::Mat23*,                      \
                                       ModelTypes<Scalar>::Mat2X*);                                                \
  template bool unproject_##name<Scalar>(const ModelTypes<Scalar>::VecX&, Scalar, const ModelTypes<Scalar>::Vec2&, \
                                         ModelTypes<Scalar>::Vec3&, ModelTypes<Scalar>::Mat32*);

/// Radius in the z = 1 plane where the radial part of radtan8 (r·d(r)) stops increasing, times 0.85;
/// 0 when it never folds back within r ≤ 100 (estimated when the file gives rpmax = −1).
template <typename Scalar>
Scalar estimate_rpmax_radtan8(const typename ModelTypes<Scalar>::VecX& params);

}  // namespace vkvio::camera::detail
