// SPDX-License-Identifier: BSD-3-Clause
// Public API: odometry::Odometry, the whole pipeline fed from the caller's own loop (push_imu,
// push_frame_set, take_results or a callback, finish), with OdometryConfig, FrameResult (the
// pose, velocity, biases and per-frame timings) and Health. examples/cpp/live_odometry.cpp uses it.
#pragma once

#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/odometry/odometry.hpp"
