// SPDX-License-Identifier: BSD-3-Clause
// The frame's average scene depth that the frontend's next frame starts its guesses from.
#pragma once

#include "vkvio/backend/sliding_window.hpp"
#include "vkvio/core/observations.hpp"

namespace vkvio::backend {

/// Harmonic mean of the observing cameras' distances over every observation of `frame` whose
/// landmark and host frame are in the window (E.1); `fallback_m` when there is none. Each
/// observation's term is computed in parallel and the terms summed in frame order (cameras, then
/// keypoints), so the result is the same bits for any thread count.
template <typename Scalar>
double harmonic_average_depth_m(const SlidingWindow<Scalar>& window, const FrameObservations& frame, double fallback_m);

}  // namespace vkvio::backend
