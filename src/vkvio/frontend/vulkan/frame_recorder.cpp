// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/frame_recorder.hpp"

#include <vulkan/vulkan.h>

namespace vkvio::frontend::vulkan {

FrameRecorder::FrameRecorder(const FrameLayout& layout, FrameResources& resources, const FrontendConfig& config,
                             const VulkanTuning& tuning)
    : layout_(&layout), resources_(&resources), config_(&config), tuning_(&tuning) {}

bool FrameRecorder::level0_from_upload(InputFormat format) const {
  const bool wanted =
      tuning_->level0_from_upload && (format == InputFormat::Gray8 || tuning_->level0_from_upload_16bit);
  return wanted && PyramidPass::can_read_level0_from_upload(layout_->atlas);
}

bool FrameRecorder::cam0_slots_to_host(RecordPart part) const {
  // Straight into readback memory unless the matching pass reads them from device memory (and,
  // with results_to_host, copies them into readback memory itself).
  const bool matched_from_slots = part == RecordPart::Whole && layout_->num_cameras() > 1 && layout_->cells0() > 0;
  return tuning_->results_to_host && !matched_from_slots;
}

bool FrameRecorder::others_detected_first(RecordPart part) const {
  return tuning_->detect_before_matching && part == RecordPart::Whole && config_->detection_nonoverlap &&
         layout_->num_cameras() > 1;
}

void FrameRecorder::stamp(const Frame& f, Stamp which) const {
  if (tuning_->gpu_timestamps) f.timestamps.write(f.rec, which);
}

void FrameRecorder::record(RecordPart part, const FrameState& state, gpu::CommandRecorder& rec,
                           gpu::TimestampQueries& timestamps, gpu::CommandRecorder::Usage usage) const {
  const Frame f{part, state, rec, timestamps, usage == gpu::CommandRecorder::Usage::Reusable};
  rec.begin(usage);
  if (part != RecordPart::FromMatching) {
    if (tuning_->gpu_timestamps) timestamps.reset(rec);
    stamp(f, kStart);
    record_upload_copy(f);
    stamp(f, kUploaded);
    record_pyramids(f);
    stamp(f, kPyramids);
    record_temporal_tracking(f);
    stamp(f, kTracked);
    record_cam0_detection(f);
    if (others_detected_first(part)) record_nonoverlap_detection(f);  // no barrier between the two
    f.rec.compute_barrier();
    stamp(f, kDetected);
  }
  if (part == RecordPart::UntilDetection) {
    record_cam0_readback(f);
    rec.end();
    return;
  }
  const bool matched = record_matching(f);
  stamp(f, kMatched);
  if (!others_detected_first(part) && config_->detection_nonoverlap && layout_->num_cameras() > 1) {
    if (matched) f.rec.compute_barrier();  // the matches mark the cells the detection skips
    record_nonoverlap_detection(f);
  }
  stamp(f, kDetectedOthers);
  record_result_copy(f);
  rec.to_host_barrier();
  stamp(f, kEnd);
  rec.end();
}

void FrameRecorder::record_upload_copy(const Frame& f) const {
  // With level 0 read by the level-1 dispatch (which also copies the occupancy seeds): no copy and
  // no barrier.
  if (level0_from_upload(f.state.format)) return;
  const FrameLayout& l = *layout_;
  const FrameResources& r = *resources_;
  const uint32_t current = f.state.current_base(l.atlas_half_elements);
  std::vector<VkBufferCopy> image_copies;
  for (int cam = 0; cam < l.num_cameras(); ++cam) {
    image_copies.push_back({l.atlas.level0_upload_offset_bytes(cam),
                            uint64_t{current + l.atlas.level_offset(cam, 0)} * 2,
                            uint64_t(l.atlas.width(cam)) * uint64_t(l.atlas.height(cam)) * 2});
  }
  f.rec.copy_regions(r.upload, r.atlas, image_copies);
  f.rec.copy(r.upload, r.occupancy, uint64_t{l.total_cells} * 4, l.upload_occupancy, 0);
  f.rec.transfer_to_compute_barrier();
}

void FrameRecorder::record_pyramids(const Frame& f) const {
  PyramidPass::RecordOptions pyramid;
  pyramid.base = static_cast<std::size_t>(f.state.parity);
  pyramid.batch_cameras = tuning_->batch_cameras;
  if (level0_from_upload(f.state.format)) {
    pyramid.level0_from_upload = true;
    pyramid.level0_8bit = f.state.format == InputFormat::Gray8;
    pyramid.seed_words = layout_->total_cells;
    pyramid.seed_first_word = static_cast<uint32_t>(layout_->upload_occupancy / 4);
  }
  resources_->pyramid->record(f.rec, resources_->pyramid_bindings, pyramid);  // ends with a barrier
}

void FrameRecorder::record_tracking(gpu::CommandRecorder& rec, uint32_t first_job, uint32_t num_jobs,
                                    uint32_t total_groups, const std::vector<uint32_t>& groups_per_job) const {
  const FrameResources& r = *resources_;
  if (tuning_->batch_cameras) {
    r.track->record(rec, r.track_set, first_job, num_jobs, total_groups);
  } else {
    for (uint32_t j = 0; j < num_jobs; ++j) r.track->record(rec, r.track_set, first_job + j, 1, groups_per_job[j]);
  }
}

void FrameRecorder::record_temporal_tracking(const Frame& f) const {
  if (!f.state.has_previous) return;
  const FrameResources& r = *resources_;
  const int num_cams = layout_->num_cameras();
  if (!f.indirect) {
    record_tracking(f.rec, 0, static_cast<uint32_t>(num_cams), f.state.temporal_groups, f.state.num_inputs);
  } else if (tuning_->batch_cameras) {
    r.track->record_indirect(f.rec, r.track_set, 0, static_cast<uint32_t>(num_cams), r.upload,
                             layout_->upload_indirect);
  } else {
    for (int cam = 0; cam < num_cams; ++cam) {
      r.track->record_indirect(f.rec, r.track_set, static_cast<uint32_t>(cam), 1, r.upload,
                               layout_->upload_indirect + uint64_t(1 + cam) * sizeof(VkDispatchIndirectCommand));
    }
  }
  f.rec.compute_barrier();
}

void FrameRecorder::record_cam0_detection(const Frame& f) const {
  const FrameResources& r = *resources_;
  r.detect->record(f.rec, cam0_slots_to_host(f.part) ? r.detect_host_set : r.detect_set,
                   detect_job(*layout_, *config_, 0, f.state.parity));
}

void FrameRecorder::record_cam0_readback(const Frame& f) const {
  // The host needs cam0's detections to compute reprojection guesses: read them back, stop here.
  const FrameLayout& l = *layout_;
  if (!cam0_slots_to_host(f.part)) {
    f.rec.compute_to_transfer_barrier();
    f.rec.copy(resources_->results, resources_->readback, uint64_t{l.cells0()} * l.k * sizeof(DetectionSlot),
               l.results_detections, l.results_detections);
  }
  f.rec.to_host_barrier();
}

bool FrameRecorder::record_matching(const Frame& f) const {
  const FrameLayout& l = *layout_;
  const int num_cams = l.num_cameras();
  if (num_cams <= 1 || l.cells0() == 0) return false;
  std::vector<uint32_t> groups;
  for (int cam = 1; cam < num_cams; ++cam) {
    groups.push_back(f.part == RecordPart::Whole
                         ? l.cells0() * l.k
                         : static_cast<uint32_t>(f.state.match_sources[static_cast<std::size_t>(cam)].size()));
  }
  record_tracking(f.rec, static_cast<uint32_t>(num_cams), static_cast<uint32_t>(num_cams - 1), f.state.matching_groups,
                  groups);
  return true;
}

void FrameRecorder::record_nonoverlap_detection(const Frame& f) const {
  const FrameLayout& l = *layout_;
  const FrameResources& r = *resources_;
  const int num_cams = l.num_cameras();
  if (!config_->detection_nonoverlap || num_cams <= 1) return;
  // No GPU pass reads the other cameras' slots: with results_to_host they go straight to readback.
  const gpu::DescriptorSet& set = tuning_->results_to_host ? r.detect_host_set : r.detect_set;
  if (tuning_->batch_cameras && l.batch_nonoverlap) {
    r.detect->record(f.rec, set, batched_nonoverlap_job(l, *config_, f.state.parity),
                     static_cast<uint32_t>(num_cams - 1));
  } else {
    for (int cam = 1; cam < num_cams; ++cam) r.detect->record(f.rec, set, detect_job(l, *config_, cam, f.state.parity));
  }
}

void FrameRecorder::record_result_copy(const Frame& f) const {
  if (tuning_->results_to_host) return;  // everything the host reads is already in readback memory
  const FrameLayout& l = *layout_;
  const int num_cams = l.num_cameras();
  const uint32_t cells0 = l.cells0();
  f.rec.compute_to_transfer_barrier();
  // Only what the host reads comes back: every detection slot, this frame's tracks (all a reusable
  // recording may see) and the matches.
  std::vector<VkBufferCopy> result_copies;
  if (l.total_cells > 0) {
    result_copies.push_back(
        {l.results_detections, l.results_detections, uint64_t{l.total_cells} * l.k * sizeof(DetectionSlot)});
  }
  for (int cam = 0; cam < num_cams; ++cam) {
    const uint64_t offset =
        l.results_tracks + uint64_t{static_cast<uint32_t>(cam)} * l.points_capacity * sizeof(TrackOutput);
    const uint64_t bytes =
        uint64_t{f.indirect ? l.points_capacity : f.state.num_inputs[static_cast<std::size_t>(cam)]} *
        sizeof(TrackOutput);
    if (f.state.has_previous && bytes > 0) result_copies.push_back({offset, offset, bytes});
  }
  if (num_cams > 1 && cells0 > 0) {
    const uint64_t offset = l.results_matches + uint64_t{cells0} * l.k * sizeof(TrackOutput);
    result_copies.push_back({offset, offset, uint64_t(num_cams - 1) * cells0 * l.k * sizeof(TrackOutput)});
  }
  f.rec.copy_regions(resources_->results, resources_->readback, result_copies);
}

}  // namespace vkvio::frontend::vulkan
