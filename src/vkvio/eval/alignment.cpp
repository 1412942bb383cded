// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/alignment.hpp"

#include <Eigen/SVD>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {

std::string_view to_string(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::Se3: return "se3";
    case AlignmentMode::Sim3: return "sim3";
    case AlignmentMode::None: return "none";
  }
  return "unknown";
}

AlignmentMode parse_alignment_mode(std::string_view name) {
  for (const auto m : {AlignmentMode::Se3, AlignmentMode::Sim3, AlignmentMode::None}) {
    if (name == to_string(m)) return m;
  }
  throw make_error("alignment '{}' is not known (expected se3, sim3 or none)", name);
}

Alignment align_points(const std::vector<Eigen::Vector3d>& p_est, const std::vector<Eigen::Vector3d>& p_gt,
                       AlignmentMode mode) {
  VKVIO_ENSURE(p_est.size() == p_gt.size(), "{} estimated points vs {} ground-truth points", p_est.size(), p_gt.size());
  Alignment result;
  result.mode = mode;
  if (mode == AlignmentMode::None) return result;
  const std::size_t n = p_est.size();
  if (n < 2) throw make_error("alignment {} needs at least 2 associated poses, found {}", to_string(mode), n);

  Eigen::Vector3d mean_est = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gt = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_est += p_est[i];
    mean_gt += p_gt[i];
  }
  mean_est /= static_cast<double>(n);
  mean_gt /= static_cast<double>(n);

  Eigen::Matrix3d cross_cov = Eigen::Matrix3d::Zero();
  double var_est = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d de = p_est[i] - mean_est;
    cross_cov += (p_gt[i] - mean_gt) * de.transpose();
    var_est += de.squaredNorm();
  }
  cross_cov /= static_cast<double>(n);
  var_est /= static_cast<double>(n);

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross_cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sign = Eigen::Vector3d::Ones();
  // Without this the optimum over orthogonal matrices can be a reflection (e.g. planar tracks).
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) sign.z() = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();

  if (mode == AlignmentMode::Sim3) {
    if (var_est <= 1e-24)
      throw make_error("sim3 alignment: the {} estimated positions coincide, no scale is defined", n);
    result.scale = svd.singularValues().dot(sign) / var_est;
  }
  result.T_gt_est = SE3d(SO3d(R), mean_gt - result.scale * (R * mean_est));
  return result;
}

}  // namespace vkvio::eval
