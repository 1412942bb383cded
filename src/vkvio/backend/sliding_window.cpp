// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/sliding_window.hpp"

namespace vkvio::backend {

template <typename Scalar>
bool SlidingWindow<Scalar>::pose_of(int64_t t_ns, SE3<Scalar>* lin, SE3<Scalar>* current, bool* linearized) const {
  if (const auto it = frame_states.find(t_ns); it != frame_states.end()) {
    if (lin != nullptr) *lin = it->second.lin.T_world_imu;
    if (current != nullptr) *current = it->second.current().T_world_imu;
    if (linearized != nullptr) *linearized = it->second.linearized;
    return true;
  }
  if (const auto it = frame_poses.find(t_ns); it != frame_poses.end()) {
    if (lin != nullptr) *lin = it->second.T_lin;
    if (current != nullptr) *current = it->second.current();
    if (linearized != nullptr) *linearized = it->second.linearized;
    return true;
  }
  return false;
}

template <typename Scalar>
VariableOrder make_variable_order(const SlidingWindow<Scalar>& window, int64_t max_state_t_ns) {
  VariableOrder order;
  for (const auto& [t_ns, pose] : window.frame_poses) {
    order.slots[t_ns] = {order.total, 6};
    order.total += 6;
  }
  for (const auto& [t_ns, state] : window.frame_states) {
    if (t_ns > max_state_t_ns) break;
    order.slots[t_ns] = {order.total, 15};
    order.total += 15;
  }
  return order;
}

template struct SlidingWindow<float>;
template struct SlidingWindow<double>;
template VariableOrder make_variable_order(const SlidingWindow<float>&, int64_t);
template VariableOrder make_variable_order(const SlidingWindow<double>&, int64_t);

}  // namespace vkvio::backend
