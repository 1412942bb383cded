// SPDX-License-Identifier: BSD-3-Clause
// Public API: the value types every entry point speaks. Timestamps are int64 nanoseconds (t_ns);
// images are 16-bit grey views (Image16) grouped per camera into a FrameSet; IMU samples are in
// the IMU frame (rad/s, m/s^2); poses are SE3d with T_a_b mapping b to a.
#pragma once

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/image.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/core/se3.hpp"
#include "vkvio/core/so3.hpp"
#include "vkvio/core/time.hpp"
