// SPDX-License-Identifier: BSD-3-Clause
// Duplicate tracks in cameras other than cam0. Basalt keeps a camera-i track after its cam0 track
// ends (Basalt checks only pairs); cam0 then re-detects the corner in the emptied cell and
// matches it into camera i, where KLT converges onto the corner the old track still follows. A
// camera standing still keeps both forever, so camera i gains a track each time (EuRoC V1_01
// looped: cam1 69 → 170 points in 60 laps, 74 of 90 orphans within 1 px of another point) and a
// parked robot's frontend grows without bound in memory and time (and the Vulkan frontend's fixed
// point buffers run out). Both frontends drop such duplicates with this one rule.
#pragma once

#include <cstdint>
#include <vector>

#include "vkvio/core/observations.hpp"

namespace vkvio::frontend {

/// For each point of `points` (one camera ≥ 1, ascending id): 1 when it lies within `radius_px`
/// (strictly) of a point that outranks it and is kept, else 0. A point with a cam0 partner (same id
/// in `cam0`, ascending id) outranks one without; among equals the older (lower id) wins, so the
/// track whose cam0 track ended gives way to the new stereo pair. radius_px 0 marks nothing.
[[nodiscard]] std::vector<uint8_t> duplicate_tracks(const std::vector<Keypoint>& points,
                                                    const std::vector<Keypoint>& cam0, float radius_px);

/// Removes from `points` those duplicate_tracks() marks, keeping the others' order (for a frontend
/// that keeps nothing per point beside the keypoint; the CPU one also drops its templates).
void erase_duplicate_tracks(std::vector<Keypoint>& points, const std::vector<Keypoint>& cam0, float radius_px);

}  // namespace vkvio::frontend
