// SPDX-License-Identifier: BSD-3-Clause
// The camera models of Basalt: pinhole, pinhole-radtan8 (EuRoC's radtan is radtan8 with
// k3..k6 = 0), Kannala-Brandt 4, double sphere, EUCM, UCM. One class holds any of them so rigs can
// mix models; the math of each model lives in its own .cpp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace vkvio::camera {

enum class CameraType { Pinhole, PinholeRadtan8, KannalaBrandt4, DoubleSphere, Eucm, Ucm };

/// Basalt's JSON names: "pinhole", "pinhole-radtan8", "kb4", "ds", "eucm", "ucm".
std::string_view camera_type_name(CameraType type);
/// Throws vkvio::Error naming the accepted names when `name` is unknown.
CameraType camera_type_from_name(std::string_view name);
/// Number of intrinsic parameters (fx fy cx cy first); radtan8 has 12 (+ rpmax held separately).
int num_params(CameraType type);
/// Names of the intrinsic parameters in Basalt's JSON order, e.g. {"fx","fy","cx","cy","xi","alpha"}.
const std::vector<std::string>& param_names(CameraType type);

/// A camera model with its intrinsics. `Scalar` is float (frontend) or double (backend, calibration);
/// both are instantiated in the .cpp files.
template <typename Scalar>
class CameraModel {
 public:
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Mat23 = Eigen::Matrix<Scalar, 2, 3>;
  using Mat32 = Eigen::Matrix<Scalar, 3, 2>;
  using Mat2X = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  CameraModel() = default;
  /// Throws vkvio::Error if params.size() != num_params(type).
  CameraModel(CameraType type, const VecX& params, Scalar rpmax = Scalar(0));

  [[nodiscard]] CameraType type() const { return type_; }
  [[nodiscard]] const VecX& params() const { return params_; }
  /// pinhole-radtan8 only: radius in the z = 1 plane beyond which projection is invalid (0 = none).
  [[nodiscard]] Scalar rpmax() const { return rpmax_; }

  /// Projects a point in the camera frame to pixels. Returns false where the model is not valid
  /// (the outputs are then unspecified). Jacobians are filled when non-null.
  bool project(const Vec3& p_cam, Vec2& px_out, Mat23* d_px_d_p = nullptr, Mat2X* d_px_d_params = nullptr) const;
  /// Unprojects a pixel to a unit bearing. Returns false outside the model's valid domain.
  bool unproject(const Vec2& px, Vec3& bearing_out, Mat32* d_bearing_d_px = nullptr) const;

  template <typename Other>
  [[nodiscard]] CameraModel<Other> cast() const {
    return CameraModel<Other>(type_, params_.template cast<Other>(), static_cast<Other>(rpmax_));
  }

 private:
  CameraType type_ = CameraType::Pinhole;
  VecX params_ = VecX::Zero(4);
  Scalar rpmax_ = Scalar(0);
};

}  // namespace vkvio::camera
