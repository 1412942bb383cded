// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/camera/camera_model.hpp"

#include <array>

#include "vkvio/camera/camera_model_detail.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::camera {
namespace {

constexpr std::array<CameraType, 6> kAllTypes = {CameraType::Pinhole,        CameraType::PinholeRadtan8,
                                                 CameraType::KannalaBrandt4, CameraType::DoubleSphere,
                                                 CameraType::Eucm,           CameraType::Ucm};

}  // namespace

std::string_view camera_type_name(CameraType type) {
  switch (type) {
    case CameraType::Pinhole: return "pinhole";
    case CameraType::PinholeRadtan8: return "pinhole-radtan8";
    case CameraType::KannalaBrandt4: return "kb4";
    case CameraType::DoubleSphere: return "ds";
    case CameraType::Eucm: return "eucm";
    case CameraType::Ucm: return "ucm";
  }
  VKVIO_ENSURE(false, "unknown CameraType {}", static_cast<int>(type));
  return {};
}

CameraType camera_type_from_name(std::string_view name) {
  std::string accepted;
  for (const CameraType type : kAllTypes) {
    if (camera_type_name(type) == name) return type;
    accepted += (accepted.empty() ? "" : ", ") + std::string(camera_type_name(type));
  }
  throw make_error("camera_type \"{}\" is not supported (expected one of: {})", name, accepted);
}

const std::vector<std::string>& param_names(CameraType type) {
  static const std::vector<std::string> pinhole = {"fx", "fy", "cx", "cy"};
  static const std::vector<std::string> radtan8 = {"fx", "fy", "cx", "cy", "k1", "k2",
                                                   "p1", "p2", "k3", "k4", "k5", "k6"};
  static const std::vector<std::string> kb4 = {"fx", "fy", "cx", "cy", "k1", "k2", "k3", "k4"};
  static const std::vector<std::string> ds = {"fx", "fy", "cx", "cy", "xi", "alpha"};
  static const std::vector<std::string> eucm = {"fx", "fy", "cx", "cy", "alpha", "beta"};
  static const std::vector<std::string> ucm = {"fx", "fy", "cx", "cy", "alpha"};
  switch (type) {
    case CameraType::Pinhole: return pinhole;
    case CameraType::PinholeRadtan8: return radtan8;
    case CameraType::KannalaBrandt4: return kb4;
    case CameraType::DoubleSphere: return ds;
    case CameraType::Eucm: return eucm;
    case CameraType::Ucm: return ucm;
  }
  VKVIO_ENSURE(false, "unknown CameraType {}", static_cast<int>(type));
  return pinhole;
}

int num_params(CameraType type) { return static_cast<int>(param_names(type).size()); }

template <typename Scalar>
CameraModel<Scalar>::CameraModel(CameraType type, const VecX& params, Scalar rpmax)
    : type_(type), params_(params), rpmax_(rpmax) {
  if (params.size() != num_params(type)) {
    throw make_error("camera model \"{}\" needs {} intrinsic parameters, got {}", camera_type_name(type),
                     num_params(type), params.size());
  }
  for (Eigen::Index i = 0; i < params.size(); ++i) {
    if (!std::isfinite(params[i])) {
      throw make_error("camera model \"{}\": parameter {} is not finite", camera_type_name(type),
                       param_names(type)[static_cast<std::size_t>(i)]);
    }
  }
  if (type == CameraType::PinholeRadtan8) {
    // Monado's files write rpmax = −1 for "estimate it from the distortion".
    if (rpmax_ < Scalar(0)) rpmax_ = detail::estimate_rpmax_radtan8<Scalar>(params_);
  } else {
    rpmax_ = Scalar(0);
  }
}

template <typename Scalar>
bool CameraModel<Scalar>::project(const Vec3& p_cam, Vec2& px_out, Mat23* d_px_d_p, Mat2X* d_px_d_params) const {
  if (d_px_d_params != nullptr) d_px_d_params->setZero(2, params_.size());
  switch (type_) {
    case CameraType::Pinhole:
      return detail::project_pinhole<Scalar>(params_, rpmax_, p_cam, px_out, d_px_d_p, d_px_d_params);
    case CameraType::PinholeRadtan8:
      return detail::project_radtan8<Scalar>(params_, rpmax_, p_cam, px_out, d_px_d_p, d_px_d_params);
    case CameraType::KannalaBrandt4:
      return detail::project_kb4<Scalar>(params_, rpmax_, p_cam, px_out, d_px_d_p, d_px_d_params);
    case CameraType::DoubleSphere:
      return detail::project_ds<Scalar>(params_, rpmax_, p_cam, px_out, d_px_d_p, d_px_d_params);
    case CameraType::Eucm: return detail::project_eucm<Scalar>(params_, rpmax_, p_cam, px_out, d_px_d_p, d_px_d_params);
    case CameraType::Ucm: return detail::project_ucm<Scalar>(params_, rpmax_, p_cam, px_out, d_px_d_p, d_px_d_params);
  }
  return false;
}

template <typename Scalar>
bool CameraModel<Scalar>::unproject(const Vec2& px, Vec3& bearing_out, Mat32* d_bearing_d_px) const {
  switch (type_) {
    case CameraType::Pinhole:
      return detail::unproject_pinhole<Scalar>(params_, rpmax_, px, bearing_out, d_bearing_d_px);
    case CameraType::PinholeRadtan8:
      return detail::unproject_radtan8<Scalar>(params_, rpmax_, px, bearing_out, d_bearing_d_px);
    case CameraType::KannalaBrandt4:
      return detail::unproject_kb4<Scalar>(params_, rpmax_, px, bearing_out, d_bearing_d_px);
    case CameraType::DoubleSphere:
      return detail::unproject_ds<Scalar>(params_, rpmax_, px, bearing_out, d_bearing_d_px);
    case CameraType::Eucm: return detail::unproject_eucm<Scalar>(params_, rpmax_, px, bearing_out, d_bearing_d_px);
    case CameraType::Ucm: return detail::unproject_ucm<Scalar>(params_, rpmax_, px, bearing_out, d_bearing_d_px);
  }
  return false;
}

template class CameraModel<float>;
template class CameraModel<double>;

}  // namespace vkvio::camera
