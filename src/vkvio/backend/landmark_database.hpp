// SPDX-License-Identifier: BSD-3-Clause
// Landmarks of the window: host keyframe camera, stereographic bearing, inverse distance
// and the observations that reference them. Ordered containers keep every pass deterministic.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <set>
#include <utility>

#include "vkvio/core/observations.hpp"

namespace vkvio::backend {

/// A camera of one frame: (t_ns, camera index).
struct FrameCamId {
  int64_t t_ns = 0;
  int cam = 0;
  auto operator<=>(const FrameCamId&) const = default;
};

template <typename Scalar>
struct Landmark {
  FrameCamId host;
  Eigen::Matrix<Scalar, 2, 1> u = Eigen::Matrix<Scalar, 2, 1>::Zero();  ///< stereographic bearing
  Scalar inverse_distance = 0;                                          ///< 1/m, ≥ 0
  std::map<FrameCamId, Eigen::Matrix<Scalar, 2, 1>> obs;                ///< includes the host pixel
};

template <typename Scalar>
class LandmarkDatabase {
 public:
  using LandmarkMap = std::map<KeypointId, Landmark<Scalar>>;
  /// Basalt's min_num_obs: host observation included.
  static constexpr std::size_t kMinNumObs = 2;

  [[nodiscard]] bool contains(KeypointId id) const { return landmarks_.count(id) != 0; }
  Landmark<Scalar>& at(KeypointId id) { return landmarks_.at(id); }
  [[nodiscard]] const Landmark<Scalar>& at(KeypointId id) const { return landmarks_.at(id); }
  [[nodiscard]] const Landmark<Scalar>* find(KeypointId id) const {
    const auto it = landmarks_.find(id);
    return it == landmarks_.end() ? nullptr : &it->second;
  }
  [[nodiscard]] Landmark<Scalar>* find(KeypointId id) {
    const auto it = landmarks_.find(id);
    return it == landmarks_.end() ? nullptr : &it->second;
  }
  void add(KeypointId id, Landmark<Scalar> landmark) { landmarks_[id] = std::move(landmark); }
  void add_observation(KeypointId id, FrameCamId where, const Eigen::Matrix<Scalar, 2, 1>& px) {
    landmarks_.at(id).obs[where] = px;
  }
  void remove(KeypointId id) { landmarks_.erase(id); }

  /// Drops landmarks hosted in `frames` and observations made in them, then every landmark left
  /// with fewer than kMinNumObs observations.
  void remove_frames(const std::set<int64_t>& frames_removed, const std::set<int64_t>& hosts_removed);

  [[nodiscard]] std::size_t size() const { return landmarks_.size(); }
  [[nodiscard]] std::size_t num_observations() const;
  [[nodiscard]] LandmarkMap& landmarks() { return landmarks_; }
  [[nodiscard]] const LandmarkMap& landmarks() const { return landmarks_; }

 private:
  LandmarkMap landmarks_;
};

}  // namespace vkvio::backend
