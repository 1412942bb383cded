// SPDX-License-Identifier: BSD-3-Clause
// A frame on its way through the pipeline (gate → frontend step → backend step → results), with
// what its result needs.
#pragma once

#include <chrono>
#include <cstddef>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {

struct FrameWork {
  FrameSet frames;  ///< emptied once the frontend has run
  FrameObservations observations;
  FrameResult result;
  std::chrono::steady_clock::time_point pushed_at;
  bool to_backend = false;   ///< false: dropped or skipped, only published
  std::size_t sequence = 0;  ///< frames pushed before this one (threaded: the frames published before it)
};

}  // namespace vkvio::odometry
