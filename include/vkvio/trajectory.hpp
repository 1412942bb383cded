// SPDX-License-Identifier: BSD-3-Clause
// Public API: trajectories. io::read_trajectory / write_trajectory (TUM, EuRoC and KITTI layouts)
// and eval::evaluate_trajectory, the ATE (SE(3)-aligned) and RTE of an estimate against ground truth.
#pragma once

#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/io/trajectory_io.hpp"
