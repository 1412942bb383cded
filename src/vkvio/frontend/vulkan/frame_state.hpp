// SPDX-License-Identifier: BSD-3-Clause
// What changes from one Vulkan frontend frame to the next (frame_layout.hpp and frame_resources.hpp
// hold what does not): the frame's kind, the point counts the host uploaded and where each
// uploaded point came from, and which timestamps the frame wrote.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vkvio/frontend/vulkan/vulkan_tuning.hpp"

namespace vkvio::gpu {
class TimestampQueries;
}

namespace vkvio::frontend::vulkan {

/// Whole: the frame in one command buffer. With reprojection guesses the frame is split after
/// cam0's detection (UntilDetection, then FromMatching) so that the host can compute them.
enum class RecordPart { Whole, UntilDetection, FromMatching };

struct FrameState {
  bool has_previous = false;                 ///< a previous frame's pyramids and keypoints exist
  int parity = 0;                            ///< which half of the atlas holds the current frame's pyramids
  InputFormat format = InputFormat::Gray16;  ///< of the upload buffer's images this frame
  std::vector<uint32_t> num_inputs;          ///< per camera, tracked points uploaded this frame
  /// Per camera, for each uploaded track input, the index of its keypoint in the frontend's keypoints.
  std::vector<std::vector<uint32_t>> track_sources;
  /// Per camera ≥ 1, for each uploaded match input (reprojection guesses), its cam0 detection slot.
  std::vector<std::vector<uint32_t>> match_sources;
  /// Workgroups of this frame's tracking dispatches (the jobs' points; see UploadWriter::write_track_jobs).
  uint32_t temporal_groups = 0, matching_groups = 0;
  /// The other cameras' non-overlap detection ran beside cam0's, before the matching
  /// (VulkanTuning::detect_before_matching): the reader drops what lies in cells the matches occupy.
  bool others_detected_first = false;
  gpu::TimestampQueries* timestamps = nullptr;  ///< those of the frame just run

  /// Element offset in the atlas of this frame's pyramids and of the previous frame's.
  [[nodiscard]] uint32_t current_base(uint32_t half_elements) const { return parity == 0 ? 0 : half_elements; }
  [[nodiscard]] uint32_t previous_base(uint32_t half_elements) const { return parity == 0 ? half_elements : 0; }
  /// The next frame: the other atlas half, with this one as its previous frame.
  void advance() {
    has_previous = true;
    parity ^= 1;
  }
};

}  // namespace vkvio::frontend::vulkan
