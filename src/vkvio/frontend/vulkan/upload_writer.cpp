// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/upload_writer.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstring>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"
#include "vkvio/frontend/nonoverlap_cells.hpp"
#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"

namespace vkvio::frontend::vulkan {

UploadWriter::UploadWriter(const FrameLayout& layout, const FrontendConfig& config, const VulkanTuning& tuning,
                           gpu::Buffer& upload)
    : layout_(&layout), config_(&config), tuning_(&tuning), upload_(&upload) {}

namespace {

// Pieces of a frame's images copied or narrowed in parallel: large enough that a frame of EuRoC
// size takes a handful (each piece a worker to wake), small enough to spread a 2x2880x2160 frame.
constexpr std::size_t kPiecePixels = 128 * 1024;

// Restrict-qualified locals: a byte store may alias anything, so without them the compiler reloads
// every pointer and count after each store and the loop does not vectorise (3x slower than memcpy).
bool narrow_pixels(const uint16_t* __restrict source, uint8_t* __restrict narrow, std::size_t pixels) {
  uint16_t low_bits = 0;
  for (std::size_t k = 0; k < pixels; ++k) {
    narrow[k] = static_cast<uint8_t>(source[k] >> 8);
    low_bits = static_cast<uint16_t>(low_bits | source[k]);
  }
  return (low_bits & 0xFFu) == 0;
}

// The pieces run isolated: a thread waiting for them here must not pick up an unrelated task of
// the same arena (a backend linearisation, an image decode) and make the frame wait for it.
template <typename Body>
void for_each_piece(std::size_t pieces, const Body& body) {
  tbb::this_task_arena::isolate([&] { tbb::parallel_for(std::size_t{0}, pieces, body); });
}

}  // namespace

InputFormat UploadWriter::write_images(const FrameSet& frames, bool try_8bit) {
  cut_into_pieces(frames);
  if (try_8bit && narrow_pieces()) return InputFormat::Gray8;
  // The one large host copy of the frame, split over cores (memcpy is bandwidth-bound).
  for_each_piece(pieces_.size(), [&](std::size_t i) {
    const Piece& piece = pieces_[i];
    std::memcpy(piece.destination + piece.first_pixel * sizeof(uint16_t), piece.source,
                piece.pixels * sizeof(uint16_t));
  });
  return InputFormat::Gray16;
}

void UploadWriter::cut_into_pieces(const FrameSet& frames) {
  std::byte* upload = upload_->mapped().data();
  pieces_.clear();
  for (int cam = 0; cam < layout_->num_cameras(); ++cam) {
    const Image16& image = frames.images[static_cast<std::size_t>(cam)];
    std::byte* destination = upload + layout_->atlas.level0_upload_offset_bytes(cam);
    for (std::size_t begin = 0; begin < image.size(); begin += kPiecePixels) {
      pieces_.push_back({image.data() + begin, destination, begin, std::min(kPiecePixels, image.size() - begin)});
    }
  }
  piece_is_8bit_.assign(pieces_.size(), 0);
}

bool UploadWriter::narrow_pieces() {
  // Each pixel's high byte where the GPU reads 8-bit level-0 pixels (the camera's 16-bit room), and
  // whether every low byte is 0: then the narrow image is the same image (the GPU takes v << 8).
  // Half the bytes to write into upload memory and for the GPU to read; the pass reads the frame
  // once, as the copy does.
  for_each_piece(pieces_.size(), [&](std::size_t i) {
    const Piece& piece = pieces_[i];
    piece_is_8bit_[i] =
        narrow_pixels(piece.source, reinterpret_cast<uint8_t*>(piece.destination) + piece.first_pixel, piece.pixels);
  });
  return std::all_of(piece_is_8bit_.begin(), piece_is_8bit_.end(), [](uint8_t is_8bit) { return is_8bit != 0; });
}

void UploadWriter::widen_8bit_images() {
  // Each camera's image from its end: the 8-bit image occupies the first half of the 16-bit one's room.
  for (int cam = 0; cam < layout_->num_cameras(); ++cam) {
    std::byte* base = upload_->mapped().data() + layout_->atlas.level0_upload_offset_bytes(cam);
    const auto* narrow = reinterpret_cast<const uint8_t*>(base);
    auto* wide = reinterpret_cast<uint16_t*>(base);
    const Eigen::Vector2i& size = layout_->image_sizes[static_cast<std::size_t>(cam)];
    for (std::size_t i = static_cast<std::size_t>(size.x()) * static_cast<std::size_t>(size.y()); i-- > 0;) {
      wide[i] = static_cast<uint16_t>(narrow[i] << 8);
    }
  }
}

void UploadWriter::write_track_inputs(FrameState& state, KeypointsPerCamera& keypoints,
                                      const KeypointsPerCamera* predicted_px) {
  const FrameLayout& l = *layout_;
  std::byte* upload = upload_->mapped().data();
  const std::size_t num_cams = static_cast<std::size_t>(l.num_cameras());
  state.num_inputs.resize(num_cams, 0);
  state.track_sources.resize(num_cams);
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    auto* inputs = reinterpret_cast<TrackInput*>(upload + l.upload_inputs) + cam * l.points_capacity;
    std::vector<uint32_t>& sources = state.track_sources[cam];
    sources.clear();
    if (!state.has_previous) {
      keypoints[cam].clear();
      state.num_inputs[cam] = 0;
      continue;
    }
    const std::vector<Keypoint>& points = keypoints[cam];
    if (points.size() > l.points_capacity) {
      throw make_error("vulkan frontend: camera {} has {} tracked points, more than the {} allocated", cam,
                       points.size(), l.points_capacity);
    }
    // Both lists ascend in id: one walk through the predictions finds each point's (what
    // find_by_id's binary search per point gives, in linear time).
    static const std::vector<Keypoint> kNoPredictions;
    const std::vector<Keypoint>& predicted =
        predicted_px != nullptr && cam < predicted_px->size() ? (*predicted_px)[cam] : kNoPredictions;
    std::size_t next_prediction = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Keypoint& kp = points[i];
      while (next_prediction < predicted.size() && predicted[next_prediction].id < kp.id) ++next_prediction;
      if (is_masked(*config_, cam, kp.px)) continue;
      Eigen::Vector2f guess = kp.px;
      if (next_prediction < predicted.size() && predicted[next_prediction].id == kp.id) {
        guess = predicted[next_prediction].px;
      }
      inputs[sources.size()] = {kp.px.x(), kp.px.y(), guess.x(), guess.y()};
      sources.push_back(static_cast<uint32_t>(i));
    }
    state.num_inputs[cam] = static_cast<uint32_t>(sources.size());
  }
}

void UploadWriter::write_occupancy_seeds(const std::function<const std::vector<uint8_t>&(std::size_t)>& seen_cells) {
  const FrameLayout& l = *layout_;
  auto* occupancy = reinterpret_cast<uint32_t*>(upload_->mapped().data() + l.upload_occupancy);
  for (std::size_t cam = 0; cam < static_cast<std::size_t>(l.num_cameras()); ++cam) {
    const auto cells = static_cast<std::size_t>(l.grids[cam].num_cells());
    uint32_t* cam_cells = occupancy + l.cell_offset[cam];
    if (cam == 0) {
      std::fill(cam_cells, cam_cells + cells, 0u);
    } else if (config_->detection_nonoverlap) {
      const std::vector<uint8_t>& seen = seen_cells(cam);
      for (std::size_t c = 0; c < cells; ++c) cam_cells[c] = seen.empty() ? 0u : seen[c];
    } else {
      std::fill(cam_cells, cam_cells + cells, 1u);
    }
  }
}

void UploadWriter::write_track_jobs(RecordPart part, FrameState& state) {
  const FrameLayout& l = *layout_;
  const int num_cams = l.num_cameras();
  const uint32_t current = state.current_base(l.atlas_half_elements);
  const uint32_t previous = state.previous_base(l.atlas_half_elements);
  const uint32_t cells0 = l.cells0();
  auto* jobs = reinterpret_cast<TrackParams*>(upload_->mapped().data() + l.upload_jobs);
  // Batched, a job's workgroups follow the previous job's in one dispatch; else each job starts at 0.
  const bool batch = tuning_->batch_cameras;
  if (part != RecordPart::FromMatching) {
    state.temporal_groups = 0;
    for (int cam = 0; cam < num_cams; ++cam) {
      TrackParams p = track_job(l, *config_, cam, cam, previous, current);
      p.num_points = state.has_previous ? state.num_inputs[static_cast<std::size_t>(cam)] : 0;
      p.input_mode = 0;
      p.input_offset = l.input_index(cam);
      p.output_offset = l.track_output_index(cam);
      p.first_group = batch ? state.temporal_groups : 0;
      state.temporal_groups += p.num_points;
      jobs[cam] = p;
    }
    // The workgroup counts of pre-recorded frames: all cameras batched, then each camera alone.
    auto* counts = reinterpret_cast<VkDispatchIndirectCommand*>(upload_->mapped().data() + l.upload_indirect);
    counts[0] = {state.temporal_groups, 1, 1};
    for (int cam = 0; cam < num_cams; ++cam) counts[1 + cam] = {jobs[cam].num_points, 1, 1};
  }
  if (part == RecordPart::UntilDetection) return;
  state.matching_groups = 0;
  for (int cam = 1; cam < num_cams; ++cam) {
    TrackParams p = track_job(l, *config_, 0, cam, current, current);
    p.output_offset = l.match_output_index(cam);
    if (part == RecordPart::Whole) {  // same-pixel guesses: straight from the detection slots
      p.num_points = cells0 * l.k;
      p.input_mode = 1;
      p.input_offset = static_cast<uint32_t>(l.results_detections / sizeof(DetectionSlot));  // cam0's slots
      p.copy_slots = cam == 1 && tuning_->results_to_host ? 1u : 0u;  // the host reads them from there
    } else {                                                          // host-computed guesses in the upload buffer
      p.num_points = static_cast<uint32_t>(state.match_sources[static_cast<std::size_t>(cam)].size());
      p.input_mode = 0;
      p.input_offset = l.input_index(cam);
    }
    p.first_group = batch ? state.matching_groups : 0;
    state.matching_groups += p.num_points;
    jobs[num_cams + cam - 1] = p;
  }
}

void UploadWriter::write_match_inputs(gpu::Buffer& readback, const RigGeometry& rig, double depth_m,
                                      FrameState& state) {
  const FrameLayout& l = *layout_;
  readback.invalidate();
  const auto* slots = reinterpret_cast<const DetectionSlot*>(readback.mapped().data() + l.results_detections);
  const uint32_t cells0 = l.cells0();
  const auto num_cams = static_cast<std::size_t>(l.num_cameras());
  state.match_sources.assign(num_cams, {});
  for (std::size_t cam = 1; cam < num_cams; ++cam) {
    auto* inputs = reinterpret_cast<TrackInput*>(upload_->mapped().data() + l.upload_inputs) + cam * l.points_capacity;
    for (uint32_t s = 0; s < cells0 * l.k; ++s) {
      if (slots[s].score == 0) continue;
      const Eigen::Vector2f px(static_cast<float>(slots[s].x()), static_cast<float>(slots[s].y()));
      const std::optional<Eigen::Vector2f> guess = rig.reproject(px, 0, cam, depth_m);
      if (!guess || is_masked(*config_, cam, *guess)) continue;  // as the CPU frontend: no guess, no match
      inputs[state.match_sources[cam].size()] = {px.x(), px.y(), guess->x(), guess->y()};
      state.match_sources[cam].push_back(s);
    }
  }
}

}  // namespace vkvio::frontend::vulkan
