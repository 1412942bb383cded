// SPDX-License-Identifier: BSD-3-Clause
// Deterministic keypoint ids, identical in both frontends: new detections of a frame are
// numbered in cell order (column-major cell index), then descending FAST score, ties by y then x;
// cameras in index order (cam0's detections first). One 64-bit counter per frontend, from 0,
// never reused.
#pragma once

#include <vector>

#include "vkvio/core/observations.hpp"

namespace vkvio::frontend {

/// A fresh detection before it has an id.
struct NewKeypoint {
  int cell = 0;
  int x = 0;  ///< level-0 pixel column (FAST positions are integers)
  int y = 0;
  int score = 0;
};

/// The id order: cell, then descending score, then y, then x.
bool precedes_in_id_order(const NewKeypoint& a, const NewKeypoint& b);

/// The keypoint with `id` in a list sorted by ascending id (as each camera's tracks are), or null.
const Keypoint* find_by_id(const std::vector<Keypoint>& ascending_ids, KeypointId id);

class KeypointIdAllocator {
 public:
  [[nodiscard]] KeypointId next_id() const { return next_; }
  /// Sorts `fresh` into id order and appends them to `out` with consecutive new ids.
  void assign(std::vector<NewKeypoint> fresh, std::vector<Keypoint>& out);

 private:
  KeypointId next_ = 0;
};

}  // namespace vkvio::frontend
