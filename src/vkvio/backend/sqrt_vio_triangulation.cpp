// SPDX-License-Identifier: BSD-3-Clause
// SqrtVioEstimator's triangulation of a keyframe's new landmarks (Basalt_facts B.6).
#include <vector>

#include "vkvio/backend/sqrt_vio_estimator.hpp"
#include "vkvio/backend/stereographic.hpp"
#include "vkvio/backend/triangulation.hpp"

namespace vkvio::backend {
namespace {

const Keypoint* find_keypoint(const std::vector<Keypoint>& kps, KeypointId id) {
  const auto it =
      std::lower_bound(kps.begin(), kps.end(), id, [](const Keypoint& k, KeypointId v) { return k.id < v; });
  return it != kps.end() && it->id == id ? &*it : nullptr;
}

}  // namespace

template <typename Scalar>
void SqrtVioEstimator<Scalar>::triangulate_new_landmarks(const FrameObservations& frame, int cam, int* created) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const int num_cams = static_cast<int>(window_.cameras.size());
  const int64_t t_ns = frame.t_ns;
  SE3<Scalar> T_w_i_host;
  window_.pose_of(t_ns, nullptr, &T_w_i_host);
  const SE3<Scalar> T_c_w_host = (T_w_i_host * window_.T_i_c[cam]).inverse();

  std::vector<std::pair<FrameCamId, Vec2>> gathered;
  for (const Keypoint& kp : frame.cams[cam]) {
    if (window_.landmarks.contains(kp.id)) continue;
    Vec3 f0;
    if (!window_.cameras[cam].unproject(kp.px.template cast<Scalar>(), f0)) continue;

    // Every observation of this id in the window, ordered by (t_ns, camera).
    gathered.clear();
    const int64_t in_prior_ns =
        config_.exclude_prior_observations ? prior_observations_.newest_in_prior_ns(kp.id) : INT64_MIN;
    for (const auto& [t_obs, obs_frame] : frames_) {
      if (t_obs <= in_prior_ns) continue;
      for (int c = 0; c < num_cams; ++c) {
        if (const Keypoint* k = find_keypoint(obs_frame.cams[c], kp.id)) {
          gathered.emplace_back(FrameCamId{t_obs, c}, k->px.template cast<Scalar>());
        }
      }
    }

    std::optional<TriangulatedPoint<Scalar>> accepted;
    for (const auto& [where, px] : gathered) {
      SE3<Scalar> T_w_i_obs;
      if (!window_.pose_of(where.t_ns, nullptr, &T_w_i_obs)) continue;
      const SE3<Scalar> T_0_1 = T_c_w_host * T_w_i_obs * window_.T_i_c[where.cam];
      if (double(T_0_1.translation().norm()) < config_.min_triangulation_dist_m) continue;
      Vec3 f1;
      if (!window_.cameras[where.cam].unproject(px, f1)) continue;
      const TriangulatedPoint<Scalar> p = triangulate_dlt(f0, f1, T_0_1);
      if (p.bearing.allFinite() && std::isfinite(p.inverse_distance) && p.inverse_distance > 0 &&
          p.inverse_distance < Scalar(3)) {
        accepted = p;
        break;
      }
    }
    if (!accepted) continue;

    Landmark<Scalar> lm;
    lm.host = {t_ns, cam};
    lm.u = stereographic_project(accepted->bearing);
    lm.inverse_distance = accepted->inverse_distance;
    for (const auto& [where, px] : gathered) lm.obs[where] = px;
    window_.landmarks.add(kp.id, std::move(lm));
    ++*created;
  }
}

template void SqrtVioEstimator<float>::triangulate_new_landmarks(const FrameObservations&, int, int*);
template void SqrtVioEstimator<double>::triangulate_new_landmarks(const FrameObservations&, int, int*);

}  // namespace vkvio::backend
