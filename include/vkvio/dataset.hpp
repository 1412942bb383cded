// SPDX-License-Identifier: BSD-3-Clause
// Public API: recorded input. io::open_dataset opens any supported folder layout (EuRoC/ASL,
// TUM-VI, Monado SLAM, KITTI) or ROS 1/ROS 2 bag (BagOptions) as a DatasetReader that loads frame
// sets on demand; FrameStream decodes them ahead on a thread.
#pragma once

#include "vkvio/io/bag_options.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
