// SPDX-License-Identifier: BSD-3-Clause
// Pinhole: u = fx x/z + cx, valid iff z ≥ ε_s; unprojection is always valid.
#include "vkvio/camera/camera_model_detail.hpp"

namespace vkvio::camera::detail {

template <typename Scalar>
bool project_pinhole(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                     const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,
                     typename ModelTypes<Scalar>::Mat23* d_px_d_p, typename ModelTypes<Scalar>::Mat2X* d_px_d_params) {
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Scalar x = p.x(), y = p.y(), z = p.z();
  const bool valid = z >= eps_sqrt<Scalar>();
  const Scalar mx = x / z;
  const Scalar my = y / z;
  px_out << fx * mx + cx, fy * my + cy;
  if (d_px_d_p != nullptr) {
    *d_px_d_p << fx / z, Scalar(0), -fx * mx / z, Scalar(0), fy / z, -fy * my / z;
  }
  if (d_px_d_params != nullptr) {
    auto& J = *d_px_d_params;
    J(0, 0) = mx;
    J(1, 1) = my;
    J(0, 2) = Scalar(1);
    J(1, 3) = Scalar(1);
  }
  return valid;
}

template <typename Scalar>
bool unproject_pinhole(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                       const typename ModelTypes<Scalar>::Vec2& px, typename ModelTypes<Scalar>::Vec3& b_out,
                       typename ModelTypes<Scalar>::Mat32* d_b_d_px) {
  using Vec3 = typename ModelTypes<Scalar>::Vec3;
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Vec3 v((px.x() - cx) / fx, (px.y() - cy) / fy, Scalar(1));
  b_out = v.normalized();
  if (d_b_d_px != nullptr) {
    const auto d_b_d_v = d_normalized_d_v<Scalar>(v);
    d_b_d_px->col(0) = d_b_d_v.col(0) / fx;
    d_b_d_px->col(1) = d_b_d_v.col(1) / fy;
  }
  return true;
}

VKVIO_INSTANTIATE_CAMERA_MODEL(pinhole, float)
VKVIO_INSTANTIATE_CAMERA_MODEL(pinhole, double)

}  // namespace vkvio::camera::detail
