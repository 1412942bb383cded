// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/average_depth.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <vector>

#include "vkvio/backend/reprojection.hpp"

namespace vkvio::backend {

template <typename Scalar>
double harmonic_average_depth_m(const SlidingWindow<Scalar>& window, const FrameObservations& frame,
                                double fallback_m) {
  // A landmark look-up and a transform per observation, ~300-600 of them at the end of every
  // frame: in parallel, with each term in its own slot for the ordered sum.
  SE3<Scalar> T_w_i_target;
  window.pose_of(frame.t_ns, nullptr, &T_w_i_target);
  std::vector<std::size_t> first(frame.cams.size() + 1, 0);
  for (std::size_t cam = 0; cam < frame.cams.size(); ++cam) first[cam + 1] = first[cam] + frame.cams[cam].size();
  std::vector<double> terms(first.back(), 0.0);
  std::vector<char> has_term(first.back(), 0);
  // One flat range over every camera's keypoints: the tasks balance across cameras of unequal
  // counts, and no parallel_for runs inside another.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, terms.size(), 32), [&](const tbb::blocked_range<std::size_t>& r) {
        ObservationGeometry<Scalar> g;
        g.T_w_i_target = T_w_i_target;
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          const auto cam =
              static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), k) - first.begin()) - 1;
          const Keypoint& kp = frame.cams[cam][k - first[cam]];
          const Landmark<Scalar>* lm = window.landmarks.find(kp.id);
          if (lm == nullptr || !window.pose_of(lm->host.t_ns, nullptr, &g.T_w_i_host)) continue;
          g.T_i_c_target = window.T_i_c[cam];
          g.T_i_c_host = window.T_i_c[lm->host.cam];
          const double norm = double(landmark_in_target(g, lm->u, lm->inverse_distance).norm());
          if (norm <= 0) continue;
          terms[k] = double(lm->inverse_distance) / norm;
          has_term[k] = 1;
        }
      });
  double sum_inverse = 0;
  int count = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (has_term[i] == 0) continue;
    sum_inverse += terms[i];
    ++count;
  }
  return count > 0 && sum_inverse > 0 ? count / sum_inverse : fallback_m;
}

template double harmonic_average_depth_m(const SlidingWindow<float>&, const FrameObservations&, double);
template double harmonic_average_depth_m(const SlidingWindow<double>&, const FrameObservations&, double);

}  // namespace vkvio::backend
