// SPDX-License-Identifier: BSD-3-Clause
// The checks of `vkvio simulate`'s options before anything is rendered: every number finite and in
// its range, and every fault able to apply to this rig and this window (a camera it has, a frame
// or a time inside the window). A fault that cannot apply is an error: sequence.json never
// records a fault that was not put into the sequence. Each error names the option (as on the
// command line), the value and the allowed range.
#pragma once

#include <cstddef>

#include "vkvio/sim/simulation.hpp"

namespace vkvio::sim {

/// The numbers alone (no file read yet). Throws vkvio::Error naming the option.
void check_simulation_values(const SimulationOptions& options);

/// The window the faults must fall in: its frames, the time of its last frame and of its last IMU
/// sample after the first frame.
struct SimulationWindow {
  std::size_t num_cameras = 0;
  std::size_t num_frames = 0;
  double last_frame_s = 0.0;
  double last_imu_s = 0.0;
};

/// The faults against the rig and the window. Throws vkvio::Error naming the option.
void check_faults_apply(const Faults& faults, const SimulationWindow& window);

}  // namespace vkvio::sim
