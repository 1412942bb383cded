// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_contract.hpp"
#include "vkvio/frontend/patch_pattern.hpp"
#include "vkvio/frontend/vulkan/environment_remedy.hpp"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::frontend::vulkan {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

uint64_t align_up(uint64_t value, uint64_t alignment) { return (value + alignment - 1) / alignment * alignment; }

const FrontendConfig& validated(const FrontendConfig& config) {
  config.validate();
  if (config.pyramid_levels + 1 > PyramidAtlas::kMaxLevels) {
    throw make_error("optical_flow_levels = {}: the Vulkan frontend supports at most {}", config.pyramid_levels,
                     PyramidAtlas::kMaxLevels - 1);
  }
  return config;
}

std::unique_ptr<gpu::Context> make_context(const gpu::ContextOptions& options) {
  try {
    return std::make_unique<gpu::Context>(options);
  } catch (const Error& e) {
    rethrow_start_fault(e);
  }
}

// A lost device or exhausted GPU memory during a frame ends the run: say which frame, and the remedy.
template <typename Work>
void with_remedy(std::size_t frame_index, int64_t t_ns, Work&& work) {
  try {
    work();
  } catch (const gpu::VulkanError& e) {
    rethrow_frame_fault(e, frame_index, t_ns);
  }
}

// The device of the options, else the config's vulkan_device.
gpu::ContextOptions with_config_device(gpu::ContextOptions options, const FrontendConfig& config) {
  if (options.device.empty()) options.device = config.vulkan_device;
  return options;
}

std::chrono::nanoseconds spin_limit(const VulkanTuning& tuning) {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::max(0.0, tuning.spin_wait_ms) * 1e6));
}

// Every camera's level 0 in the upload buffer as an image of `Pixel`s; an 8-bit image starts where
// the camera's 16-bit one would (the pyramid shader knows that offset).
template <typename Pixel>
std::vector<ImageView<Pixel>> upload_views(const gpu::Buffer& upload, const PyramidAtlas& layout,
                                           const std::vector<Eigen::Vector2i>& sizes) {
  std::vector<ImageView<Pixel>> views;
  for (std::size_t cam = 0; cam < sizes.size(); ++cam) {
    auto* data = reinterpret_cast<Pixel*>(upload.mapped().data() + layout.level0_upload_offset_bytes(static_cast<int>(cam)));
    views.push_back({data, sizes[cam].x(), sizes[cam].y(), sizes[cam].x()});
  }
  return views;
}

// Timestamp slots of one frame.
enum Stamp : uint32_t { kStart, kUploaded, kPyramids, kTracked, kDetected, kMatched, kDetectedOthers, kEnd, kStamps };

}  // namespace

/// Every buffer and descriptor set of the frontend, allocated once for the sequence's image sizes.
struct VulkanFrontend::Resources {
  PyramidAtlas layout;
  uint32_t atlas_half_elements = 0;  ///< where the second frame's pyramids start
  std::vector<uint32_t> cell_offset;  ///< per camera, first cell in the occupancy buffer
  uint32_t total_cells = 0;
  uint32_t points_capacity = 0;       ///< tracked points per camera
  uint32_t k = 1;
  // Byte offsets inside `upload`.
  uint64_t upload_inputs = 0, upload_occupancy = 0, upload_jobs = 0;
  uint64_t upload_indirect = 0;  ///< VkDispatchIndirectCommand: every camera's tracking, then each camera's
  // Byte offsets inside `results` (and `readback`).
  uint64_t results_tracks = 0, results_detections = 0, results_matches = 0;
  std::vector<uint32_t> num_inputs;   ///< per camera this frame
  std::vector<uint32_t> mask_offset, num_masks;
  uint32_t mask_stride = 0;            ///< rects per camera in the mask buffer (lists padded to one length)
  bool batch_nonoverlap = false;       ///< cameras ≥ 1 have one size: their detection is one dispatch
  // Groups of the tracking dispatches of this frame (the jobs' points; see write_track_jobs).
  uint32_t temporal_groups = 0, matching_groups = 0;

  gpu::Buffer atlas, upload, occupancy, masks, results, readback;
  std::unique_ptr<PyramidPass> pyramid;
  std::unique_ptr<FastDetectPass> detect;
  std::unique_ptr<KltTrackPass> track;
  PyramidPass::Bindings pyramid_bindings;
  gpu::DescriptorSet detect_set, detect_host_set, track_set;  ///< detect_host_set: slots → readback
  std::unique_ptr<gpu::CommandRecorder> recorder;  ///< frames recorded anew (and the split frames)
  std::unique_ptr<gpu::TimestampQueries> timestamps;
  /// Frames recorded once and reused: [8-bit input · 4 + has previous frame · 2 + parity].
  struct Prerecorded {
    std::unique_ptr<gpu::CommandRecorder> recorder;
    std::unique_ptr<gpu::TimestampQueries> timestamps;
  };
  std::array<Prerecorded, 8> prerecorded;
  gpu::TimestampQueries* frame_timestamps = nullptr;  ///< those of the frame just run
};

VulkanFrontend::VulkanFrontend(FrontendConfig config, const camera::Calibration& calibration,
                               const gpu::ContextOptions& device_options, const VulkanTuning& tuning)
    : config_(validated(config)),
      tuning_(tuning),
      rig_(calibration),
      context_(make_context(with_config_device(device_options, config_))),
      calibrated_sizes_(calibration.resolution),
      reduction_(choose_track_reduction(context_->info(), config_.vulkan_variant)) {
  if (find_patch_pattern(config_.patch_pattern) == nullptr) {
    throw make_error("optical_flow_pattern = {} is not one of 24, 50, 51, 52", config_.patch_pattern);
  }
  keypoints_.resize(rig_.num_cameras());
}

VulkanFrontend::~VulkanFrontend() = default;

const PyramidAtlas& VulkanFrontend::resources_layout() const { return resources_->layout; }

bool VulkanFrontend::cam0_slots_to_host(RecordPart part) const {
  // Straight into readback memory unless the matching pass reads them from device memory (and,
  // with results_to_host, copies them into readback memory itself).
  const bool matched_from_slots =
      part == RecordPart::Whole && rig_.num_cameras() > 1 && grids_[0].num_cells() > 0;
  return tuning_.results_to_host && !matched_from_slots;
}

void VulkanFrontend::set_depth_guess_m(double depth_m) { depth_guess_.set(depth_m); }

bool VulkanFrontend::masked(std::size_t cam, const Eigen::Vector2f& px) const { return is_masked(config_, cam, px); }

const std::vector<uint8_t>& VulkanFrontend::nonoverlap_cells(std::size_t cam) {
  return nonoverlap_.cells(cam, depth_guess_.nonoverlap_depth_m(config_), rig_, grids_, image_sizes_[0]);
}

void VulkanFrontend::allocate(const std::vector<Eigen::Vector2i>& image_sizes) {
  const gpu::Context& context = *context_;
  auto r = std::make_unique<Resources>();
  const std::size_t num_cams = image_sizes.size();
  std::vector<std::pair<int, int>> sizes;
  for (const Eigen::Vector2i& size : image_sizes) {
    sizes.emplace_back(size.x(), size.y());
    image_sizes_.push_back(size);
    grids_.push_back(make_cell_grid(size.x(), size.y(), config_.detection_grid_size_px));
  }
  r->layout = PyramidAtlas(sizes, config_.pyramid_levels + 1);
  r->atlas_half_elements = static_cast<uint32_t>(r->layout.total_elements());
  r->k = static_cast<uint32_t>(config_.detection_num_points_cell);
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    r->cell_offset.push_back(r->total_cells);
    r->total_cells += static_cast<uint32_t>(grids_[cam].num_cells());
  }
  // Tracks only ever come from detections (≤ k per cell per frame and camera); eight frames' worth
  // of detections is far more than survive, and an overflow is reported, not truncated.
  r->points_capacity = std::max<uint32_t>(4096, 8 * r->total_cells * r->k);
  const uint32_t cells0 = static_cast<uint32_t>(grids_[0].num_cells());

  r->upload_inputs = align_up(r->layout.level0_upload_bytes(), 256);
  r->upload_occupancy = align_up(r->upload_inputs + uint64_t{num_cams} * r->points_capacity * sizeof(TrackInput), 256);
  // Tracking jobs: every camera's temporal tracking, then the matching of cam0 into each other camera.
  r->upload_jobs = align_up(r->upload_occupancy + std::max<uint64_t>(4, uint64_t{r->total_cells} * 4), 256);
  r->upload_indirect = align_up(r->upload_jobs + uint64_t{2 * num_cams} * sizeof(TrackParams), 256);
  const uint64_t upload_bytes = r->upload_indirect + uint64_t{num_cams + 1} * sizeof(VkDispatchIndirectCommand);
  r->results_tracks = 0;
  r->results_detections = align_up(uint64_t{num_cams} * r->points_capacity * sizeof(TrackOutput), 256);
  r->results_matches = align_up(r->results_detections + uint64_t{r->total_cells} * r->k * sizeof(DetectionSlot), 256);
  const uint64_t results_bytes =
      r->results_matches + std::max<uint64_t>(16, uint64_t{num_cams} * cells0 * r->k * sizeof(TrackOutput));

  r->atlas = gpu::Buffer(context, 2 * r->layout.total_bytes(), gpu::MemoryDomain::DeviceLocal, "pyramid atlas");
  // Also the source of the tracking dispatches' workgroup counts (written by the host each frame).
  r->upload = gpu::Buffer(context, upload_bytes, gpu::MemoryDomain::Upload, "frame upload",
                          gpu::Buffer::kDefaultUsage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  r->occupancy = gpu::Buffer(context, std::max<uint64_t>(4, uint64_t{r->total_cells} * 4),
                             gpu::MemoryDomain::DeviceLocal, "cell occupancy");
  r->results = gpu::Buffer(context, results_bytes, gpu::MemoryDomain::DeviceLocal, "frame results");
  r->readback = gpu::Buffer(context, results_bytes, gpu::MemoryDomain::Readback, "frame readback");

  // Every camera's mask list padded (with empty rects, which contain nothing) to one length, so that
  // cameras of one size can share a detection dispatch.
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    r->num_masks.push_back(static_cast<uint32_t>(cam < config_.masks.size() ? config_.masks[cam].size() : 0));
    r->mask_stride = std::max(r->mask_stride, r->num_masks.back());
  }
  std::vector<float> rects(num_cams * r->mask_stride * 4, 0.0f);
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    r->mask_offset.push_back(static_cast<uint32_t>(cam) * r->mask_stride);
    for (uint32_t m = 0; m < r->num_masks[cam]; ++m) {
      const MaskRect& rect = config_.masks[cam][m];
      const std::size_t at = (cam * r->mask_stride + m) * 4;
      rects[at] = rect.x;
      rects[at + 1] = rect.y;
      rects[at + 2] = rect.w;
      rects[at + 3] = rect.h;
    }
  }
  r->batch_nonoverlap = true;
  for (std::size_t cam = 2; cam < num_cams; ++cam) {
    r->batch_nonoverlap = r->batch_nonoverlap && image_sizes_[cam] == image_sizes_[1];
  }
  // Constant for the whole run and a few dozen bytes: read by the GPU straight from host memory.
  r->masks = gpu::Buffer(context, std::max<std::size_t>(16, rects.size() * sizeof(float)), gpu::MemoryDomain::Upload,
                         "mask rects");
  if (!rects.empty()) std::memcpy(r->masks.mapped().data(), rects.data(), rects.size() * sizeof(float));

  const uint32_t subgroup = std::max<uint32_t>(1, context.info().subgroup_size);
  const bool cpu_device = context.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  r->pyramid = std::make_unique<PyramidPass>(context, subgroup, 8);
  r->detect = std::make_unique<FastDetectPass>(context, config_.detection_grid_size_px, config_.detection_num_points_cell,
                                               cpu_device ? 64u : 256u);
  r->track = std::make_unique<KltTrackPass>(context, *find_patch_pattern(config_.patch_pattern), reduction_);
  r->pyramid_bindings = r->pyramid->make_bindings(r->atlas, r->layout, {0, r->atlas_half_elements}, &r->upload, &r->occupancy);
  r->detect_set = r->detect->make_set(r->atlas, r->occupancy, r->masks, r->results);
  r->detect_host_set = r->detect->make_set(r->atlas, r->occupancy, r->masks, r->readback);
  // Tracks and matches are read by no later pass: written straight into host memory (no copy).
  r->track_set = r->track->make_set(r->atlas, r->upload, r->results, tuning_.results_to_host ? r->readback : r->results,
                                    r->occupancy, r->masks,
                                    gpu::BufferBinding(r->upload, r->upload_jobs, uint64_t{2 * num_cams} * sizeof(TrackParams)),
                                    r->readback);
  r->recorder = std::make_unique<gpu::CommandRecorder>(context);
  r->recorder->set_spin_wait(spin_limit(tuning_));
  r->timestamps = std::make_unique<gpu::TimestampQueries>(context, kStamps);
  r->num_inputs.assign(num_cams, 0);
  track_sources_.assign(num_cams, {});
  resources_ = std::move(r);
}

void VulkanFrontend::write_inputs(const FrameSet* frames, const KeypointsPerCamera* predicted_px) {
  Resources& r = *resources_;
  const std::size_t num_cams = rig_.num_cameras();
  std::byte* upload = r.upload.mapped().data();
  if (frames != nullptr) {  // else the caller wrote the images in place (input_images())
    // Images: the one large host copy of the frame, split over cores (memcpy is bandwidth-bound).
    constexpr std::size_t kChunk = 64 * 1024;
    std::vector<UploadPiece>& pieces = upload_pieces_;
    pieces.clear();
    for (std::size_t cam = 0; cam < num_cams; ++cam) {
      const auto* source = reinterpret_cast<const std::byte*>(frames->images[cam].data());
      std::byte* destination = upload + r.layout.level0_upload_offset_bytes(static_cast<int>(cam));
      const std::size_t bytes = frames->images[cam].size() * sizeof(uint16_t);
      for (std::size_t begin = 0; begin < bytes; begin += kChunk) {
        pieces.push_back({source + begin, destination + begin, std::min(kChunk, bytes - begin)});
      }
    }
    tbb::parallel_for(std::size_t{0}, pieces.size(),
                      [&](std::size_t i) { std::memcpy(pieces[i].destination, pieces[i].source, pieces[i].bytes); });
  }
  // Previous keypoints (with the backend's guesses); points whose previous position is masked are
  // not tracked, as on the CPU.
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    auto* inputs = reinterpret_cast<TrackInput*>(upload + r.upload_inputs) + cam * r.points_capacity;
    std::vector<uint32_t>& sources = track_sources_[cam];
    sources.clear();
    if (!has_previous_) {
      keypoints_[cam].clear();
      r.num_inputs[cam] = 0;
      continue;
    }
    const std::vector<Keypoint>& points = keypoints_[cam];
    if (points.size() > r.points_capacity) {
      throw make_error("vulkan frontend: camera {} has {} tracked points, more than the {} allocated", cam,
                       points.size(), r.points_capacity);
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Keypoint& kp = points[i];
      if (masked(cam, kp.px)) continue;
      Eigen::Vector2f guess = kp.px;
      if (predicted_px != nullptr && cam < predicted_px->size()) {
        if (const Keypoint* p = find_by_id((*predicted_px)[cam], kp.id)) guess = p->px;
      }
      inputs[sources.size()] = {kp.px.x(), kp.px.y(), guess.x(), guess.y()};
      sources.push_back(static_cast<uint32_t>(i));
    }
    r.num_inputs[cam] = static_cast<uint32_t>(sources.size());
  }
  // Occupancy seeds: cam0 starts empty; other cameras start with the cells cam0 covers (non-overlap
  // detection skips them), or all cells when that detection is off.
  auto* occupancy = reinterpret_cast<uint32_t*>(upload + r.upload_occupancy);
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    const auto cells = static_cast<std::size_t>(grids_[cam].num_cells());
    uint32_t* cam_cells = occupancy + r.cell_offset[cam];
    if (cam == 0) {
      std::fill(cam_cells, cam_cells + cells, 0u);
    } else if (config_.detection_nonoverlap) {
      const std::vector<uint8_t>& seen = nonoverlap_cells(cam);
      for (std::size_t c = 0; c < cells; ++c) cam_cells[c] = seen.empty() ? 0u : seen[c];
    } else {
      std::fill(cam_cells, cam_cells + cells, 1u);
    }
  }
}

TrackParams VulkanFrontend::track_job(int ref_cam, int tgt_cam, uint32_t ref_base, uint32_t tgt_base) const {
  const Resources& r = *resources_;
  TrackParams p{};
  p.ref_offset = ref_base + r.layout.level_offset(ref_cam, 0);
  p.tgt_offset = tgt_base + r.layout.level_offset(tgt_cam, 0);
  p.width0 = static_cast<uint32_t>(r.layout.width(ref_cam));
  p.height0 = static_cast<uint32_t>(r.layout.height(ref_cam));
  p.tgt_width0 = static_cast<uint32_t>(r.layout.width(tgt_cam));
  p.tgt_height0 = static_cast<uint32_t>(r.layout.height(tgt_cam));
  p.top_level = static_cast<uint32_t>(config_.pyramid_levels);
  p.max_iterations = static_cast<uint32_t>(config_.max_iterations);
  p.max_recovered_dist2 = config_.max_recovered_dist2_px2;
  const CellGrid& grid = grids_[static_cast<std::size_t>(tgt_cam)];
  // Camera 0's occupancy feeds its detection; the others' only the non-overlap detection.
  p.mark_occupancy = (tgt_cam == 0 || config_.detection_nonoverlap) && grid.num_cells() > 0 ? 1u : 0u;
  p.occupancy_offset = r.cell_offset[static_cast<std::size_t>(tgt_cam)];
  p.grid_x_start = static_cast<uint32_t>(grid.x_start);
  p.grid_y_start = static_cast<uint32_t>(grid.y_start);
  p.grid_cell_px = static_cast<uint32_t>(std::max(grid.cell_px, 1));
  p.grid_cols = static_cast<uint32_t>(grid.cols);
  p.grid_rows = static_cast<uint32_t>(grid.rows);
  p.tgt_mask_offset = r.mask_offset[static_cast<std::size_t>(tgt_cam)];
  p.tgt_num_masks = r.num_masks[static_cast<std::size_t>(tgt_cam)];
  return p;
}

void VulkanFrontend::write_track_jobs(RecordPart part) {
  Resources& r = *resources_;
  const int num_cams = r.layout.num_cameras();
  const uint32_t current = parity_ == 0 ? 0 : r.atlas_half_elements;
  const uint32_t previous = parity_ == 0 ? r.atlas_half_elements : 0;
  const uint32_t cells0 = static_cast<uint32_t>(grids_[0].num_cells());
  auto* jobs = reinterpret_cast<TrackParams*>(r.upload.mapped().data() + r.upload_jobs);
  // Batched, a job's workgroups follow the previous job's in one dispatch; else each job starts at 0.
  const bool batch = tuning_.batch_cameras;
  if (part != RecordPart::FromMatching) {
    r.temporal_groups = 0;
    for (int cam = 0; cam < num_cams; ++cam) {
      TrackParams p = track_job(cam, cam, previous, current);
      p.num_points = has_previous_ ? r.num_inputs[static_cast<std::size_t>(cam)] : 0;
      p.input_mode = 0;
      p.input_offset = static_cast<uint32_t>(r.upload_inputs / sizeof(TrackInput)) + static_cast<uint32_t>(cam) * r.points_capacity;
      p.output_offset = static_cast<uint32_t>(r.results_tracks / sizeof(TrackOutput)) + static_cast<uint32_t>(cam) * r.points_capacity;
      p.first_group = batch ? r.temporal_groups : 0;
      r.temporal_groups += p.num_points;
      jobs[cam] = p;
    }
    // The workgroup counts of pre-recorded frames: all cameras batched, then each camera alone.
    auto* counts = reinterpret_cast<VkDispatchIndirectCommand*>(r.upload.mapped().data() + r.upload_indirect);
    counts[0] = {r.temporal_groups, 1, 1};
    for (int cam = 0; cam < num_cams; ++cam) counts[1 + cam] = {jobs[cam].num_points, 1, 1};
  }
  if (part == RecordPart::UntilDetection) return;
  r.matching_groups = 0;
  for (int cam = 1; cam < num_cams; ++cam) {
    TrackParams p = track_job(0, cam, current, current);
    p.output_offset = static_cast<uint32_t>(r.results_matches / sizeof(TrackOutput)) + static_cast<uint32_t>(cam) * cells0 * r.k;
    if (part == RecordPart::Whole) {  // same-pixel guesses: straight from the detection slots
      p.num_points = cells0 * r.k;
      p.input_mode = 1;
      p.input_offset = static_cast<uint32_t>(r.results_detections / sizeof(DetectionSlot));  // cam0's slots
      p.copy_slots = cam == 1 && tuning_.results_to_host ? 1u : 0u;  // the host reads them from there
    } else {  // host-computed guesses in the upload buffer
      p.num_points = static_cast<uint32_t>(match_sources_[static_cast<std::size_t>(cam)].size());
      p.input_mode = 0;
      p.input_offset = static_cast<uint32_t>(r.upload_inputs / sizeof(TrackInput)) + static_cast<uint32_t>(cam) * r.points_capacity;
    }
    p.first_group = batch ? r.matching_groups : 0;
    r.matching_groups += p.num_points;
    jobs[num_cams + cam - 1] = p;
  }
}

DetectParams VulkanFrontend::detect_job(int cam) const {
  const Resources& r = *resources_;
  const uint32_t current = parity_ == 0 ? 0 : r.atlas_half_elements;
  const CellGrid& grid = grids_[static_cast<std::size_t>(cam)];
  DetectParams p = grid_detect_params(grid, r.layout.width(cam), r.layout.height(cam), config_);
  p.image_offset = current + r.layout.level_offset(cam, 0);
  p.num_masks = r.num_masks[static_cast<std::size_t>(cam)];
  p.mask_offset = r.mask_offset[static_cast<std::size_t>(cam)];
  p.occupancy_offset = r.cell_offset[static_cast<std::size_t>(cam)];
  p.output_offset = static_cast<uint32_t>(r.results_detections / sizeof(DetectionSlot)) + r.cell_offset[static_cast<std::size_t>(cam)] * r.k;
  return p;
}

void VulkanFrontend::record_tracking(gpu::CommandRecorder& rec, uint32_t first_job, uint32_t num_jobs,
                                     uint32_t total_groups, const std::vector<uint32_t>& groups_per_job) {
  Resources& r = *resources_;
  if (tuning_.batch_cameras) {
    r.track->record(rec, r.track_set, first_job, num_jobs, total_groups);
  } else {
    for (uint32_t j = 0; j < num_jobs; ++j) r.track->record(rec, r.track_set, first_job + j, 1, groups_per_job[j]);
  }
}

void VulkanFrontend::record_frame(RecordPart part, gpu::CommandRecorder& rec, gpu::TimestampQueries& ts,
                                  gpu::CommandRecorder::Usage usage) {
  Resources& r = *resources_;
  // A reusable recording must serve every frame: point counts come from the indirect buffer.
  const bool indirect = usage == gpu::CommandRecorder::Usage::Reusable;
  const auto stamp = [&](Stamp which) {
    if (tuning_.gpu_timestamps) ts.write(rec, which);
  };
  const int num_cams = r.layout.num_cameras();
  const uint32_t current = parity_ == 0 ? 0 : r.atlas_half_elements;
  const uint32_t cells0 = static_cast<uint32_t>(grids_[0].num_cells());

  rec.begin(usage);
  if (part != RecordPart::FromMatching) {
    if (tuning_.gpu_timestamps) ts.reset(rec);
    stamp(kStart);
    PyramidPass::RecordOptions pyramid;
    pyramid.base = static_cast<std::size_t>(parity_);
    pyramid.batch_cameras = tuning_.batch_cameras;
    if (level0_from_upload()) {
      // No copy and no barrier: level 1 reads level 0 from the upload buffer, writes it into the
      // atlas and copies the occupancy seeds.
      pyramid.level0_from_upload = true;
      pyramid.level0_8bit = frame_format_ == InputFormat::Gray8;
      pyramid.seed_words = r.total_cells;
      pyramid.seed_first_word = static_cast<uint32_t>(r.upload_occupancy / 4);
    } else {
      std::vector<VkBufferCopy> image_copies;
      for (int cam = 0; cam < num_cams; ++cam) {
        image_copies.push_back({r.layout.level0_upload_offset_bytes(cam), uint64_t{current + r.layout.level_offset(cam, 0)} * 2,
                                uint64_t(r.layout.width(cam)) * uint64_t(r.layout.height(cam)) * 2});
      }
      rec.copy_regions(r.upload, r.atlas, image_copies);
      rec.copy(r.upload, r.occupancy, uint64_t{r.total_cells} * 4, r.upload_occupancy, 0);
      rec.transfer_to_compute_barrier();
    }
    stamp(kUploaded);

    r.pyramid->record(rec, r.pyramid_bindings, pyramid);  // ends with a barrier
    stamp(kPyramids);

    if (has_previous_) {
      if (!indirect) {
        record_tracking(rec, 0, static_cast<uint32_t>(num_cams), r.temporal_groups, r.num_inputs);
      } else if (tuning_.batch_cameras) {
        r.track->record_indirect(rec, r.track_set, 0, static_cast<uint32_t>(num_cams), r.upload, r.upload_indirect);
      } else {
        for (int cam = 0; cam < num_cams; ++cam) {
          r.track->record_indirect(rec, r.track_set, static_cast<uint32_t>(cam), 1, r.upload,
                                   r.upload_indirect + uint64_t(1 + cam) * sizeof(VkDispatchIndirectCommand));
        }
      }
      rec.compute_barrier();
    }
    stamp(kTracked);

    r.detect->record(rec, cam0_slots_to_host(part) ? r.detect_host_set : r.detect_set, detect_job(0));
    rec.compute_barrier();
    stamp(kDetected);
  }

  if (part == RecordPart::UntilDetection) {
    // The host needs cam0's detections to compute reprojection guesses: read them back, stop here.
    if (!cam0_slots_to_host(part)) {
      rec.compute_to_transfer_barrier();
      rec.copy(r.results, r.readback, uint64_t{cells0} * r.k * sizeof(DetectionSlot), r.results_detections,
               r.results_detections);
    }
    rec.to_host_barrier();
    rec.end();
    return;
  }

  if (num_cams > 1 && cells0 > 0) {
    std::vector<uint32_t> groups;
    for (int cam = 1; cam < num_cams; ++cam) {
      groups.push_back(part == RecordPart::Whole ? cells0 * r.k
                                                 : static_cast<uint32_t>(match_sources_[static_cast<std::size_t>(cam)].size()));
    }
    record_tracking(rec, static_cast<uint32_t>(num_cams), static_cast<uint32_t>(num_cams - 1), r.matching_groups, groups);
    rec.compute_barrier();
  }
  stamp(kMatched);

  // No GPU pass reads the other cameras' slots: with results_to_host they go straight to readback.
  const gpu::DescriptorSet& others_set = tuning_.results_to_host ? r.detect_host_set : r.detect_set;
  if (config_.detection_nonoverlap && num_cams > 1) {
    if (tuning_.batch_cameras && r.batch_nonoverlap) {
      DetectParams p = detect_job(1);
      if (num_cams > 2) {
        p.camera_image_step = r.layout.level_offset(2, 0) - r.layout.level_offset(1, 0);
        p.camera_cell_step = r.cell_offset[2] - r.cell_offset[1];
        p.camera_output_step = p.camera_cell_step * r.k;
        p.camera_mask_step = r.mask_stride;
        p.num_masks = r.mask_stride;  // padded lists: the empty rects contain nothing
      }
      r.detect->record(rec, others_set, p, static_cast<uint32_t>(num_cams - 1));
    } else {
      for (int cam = 1; cam < num_cams; ++cam) r.detect->record(rec, others_set, detect_job(cam));
    }
  }
  stamp(kDetectedOthers);
  if (tuning_.results_to_host) {  // everything the host reads is already in readback memory
    rec.to_host_barrier();
    stamp(kEnd);
    rec.end();
    return;
  }
  rec.compute_to_transfer_barrier();

  // Only what the host reads comes back: every detection slot, this frame's tracks (all a reusable
  // recording may see) and the matches.
  std::vector<VkBufferCopy> result_copies;
  if (r.total_cells > 0) {
    result_copies.push_back(
        {r.results_detections, r.results_detections, uint64_t{r.total_cells} * r.k * sizeof(DetectionSlot)});
  }
  for (int cam = 0; cam < num_cams; ++cam) {
    const uint64_t offset = r.results_tracks + uint64_t{static_cast<uint32_t>(cam)} * r.points_capacity * sizeof(TrackOutput);
    const uint64_t bytes = uint64_t{indirect ? r.points_capacity : r.num_inputs[static_cast<std::size_t>(cam)]} * sizeof(TrackOutput);
    if (has_previous_ && bytes > 0) result_copies.push_back({offset, offset, bytes});
  }
  if (num_cams > 1 && cells0 > 0) {
    const uint64_t offset = r.results_matches + uint64_t{cells0} * r.k * sizeof(TrackOutput);
    result_copies.push_back({offset, offset, uint64_t(num_cams - 1) * cells0 * r.k * sizeof(TrackOutput)});
  }
  rec.copy_regions(r.results, r.readback, result_copies);
  rec.to_host_barrier();
  stamp(kEnd);
  rec.end();
}

void VulkanFrontend::read_results() {
  Resources& r = *resources_;
  r.readback.invalidate();
  const std::byte* base = r.readback.mapped().data();
  const std::size_t num_cams = keypoints_.size();
  const uint32_t cells0 = static_cast<uint32_t>(grids_[0].num_cells());

  if (has_previous_) {
    for (std::size_t cam = 0; cam < num_cams; ++cam) {
      const auto* outputs = reinterpret_cast<const TrackOutput*>(base + r.results_tracks) + cam * r.points_capacity;
      std::vector<Keypoint> kept;
      kept.reserve(track_sources_[cam].size());
      for (std::size_t i = 0; i < track_sources_[cam].size(); ++i) {
        if (outputs[i].accepted == 0) continue;
        const Keypoint& kp = keypoints_[cam][track_sources_[cam][i]];
        kept.push_back({kp.id, Eigen::Vector2f(outputs[i].x, outputs[i].y), kp.score});
      }
      keypoints_[cam] = std::move(kept);
    }
  }

  auto fresh_of = [&](std::size_t cam) {
    std::vector<NewKeypoint> fresh;
    const auto* slots = reinterpret_cast<const DetectionSlot*>(base + r.results_detections) + r.cell_offset[cam] * r.k;
    const auto cells = static_cast<uint32_t>(grids_[cam].num_cells());
    for (uint32_t s = 0; s < cells * r.k; ++s) {
      if (slots[s].score != 0) {
        fresh.push_back({static_cast<int>(s / r.k), slots[s].x(), slots[s].y(), static_cast<int>(slots[s].score)});
      }
    }
    return fresh;
  };

  // cam0's detections get ids in slot order (cell, then rank = the id order), then their matches.
  const std::size_t first_new = keypoints_[0].size();
  ids_.assign(fresh_of(0), keypoints_[0]);
  if (num_cams > 1 && cells0 > 0) {
    const auto* slots = reinterpret_cast<const DetectionSlot*>(base + r.results_detections);
    std::vector<uint32_t> new_index(cells0 * r.k, 0);  // slot → index among this frame's cam0 detections
    for (uint32_t s = 0, n = 0; s < cells0 * r.k; ++s) {
      if (slots[s].score != 0) new_index[s] = n++;
    }
    for (std::size_t cam = 1; cam < num_cams; ++cam) {
      const auto* matches = reinterpret_cast<const TrackOutput*>(base + r.results_matches) + cam * cells0 * r.k;
      if (matching_from_slots()) {
        for (uint32_t s = 0; s < cells0 * r.k; ++s) {
          if (slots[s].score == 0 || matches[s].accepted == 0) continue;
          const Keypoint& kp = keypoints_[0][first_new + new_index[s]];
          keypoints_[cam].push_back({kp.id, Eigen::Vector2f(matches[s].x, matches[s].y), kp.score});
        }
      } else {
        const std::vector<uint32_t>& sources = match_sources_[cam];
        for (std::size_t i = 0; i < sources.size(); ++i) {
          if (matches[i].accepted == 0) continue;
          const Keypoint& kp = keypoints_[0][first_new + new_index[sources[i]]];
          keypoints_[cam].push_back({kp.id, Eigen::Vector2f(matches[i].x, matches[i].y), kp.score});
        }
      }
    }
  }
  if (config_.detection_nonoverlap) {
    for (std::size_t cam = 1; cam < num_cams; ++cam) ids_.assign(fresh_of(cam), keypoints_[cam]);
  }

  // Epipolar check against cam0 (spec A.10), then duplicate tracks, on the host.
  filter_against_cam0(keypoints_, rig_, config_,
                      [this](std::size_t cam, const std::vector<uint8_t>& drop) { erase_marked(keypoints_[cam], drop); });
}

void VulkanFrontend::write_match_inputs() {
  Resources& r = *resources_;
  r.readback.invalidate();
  const auto* slots = reinterpret_cast<const DetectionSlot*>(r.readback.mapped().data() + r.results_detections);
  const uint32_t cells0 = static_cast<uint32_t>(grids_[0].num_cells());
  const double depth_m = depth_guess_.matching_depth_m(config_);
  match_sources_.assign(keypoints_.size(), {});
  for (std::size_t cam = 1; cam < keypoints_.size(); ++cam) {
    auto* inputs = reinterpret_cast<TrackInput*>(r.upload.mapped().data() + r.upload_inputs) + cam * r.points_capacity;
    for (uint32_t s = 0; s < cells0 * r.k; ++s) {
      if (slots[s].score == 0) continue;
      const Eigen::Vector2f px(static_cast<float>(slots[s].x()), static_cast<float>(slots[s].y()));
      const std::optional<Eigen::Vector2f> guess = rig_.reproject(px, 0, cam, depth_m);
      if (!guess || masked(cam, *guess)) continue;  // as the CPU frontend: no guess, no match
      inputs[match_sources_[cam].size()] = {px.x(), px.y(), guess->x(), guess->y()};
      match_sources_[cam].push_back(s);
    }
  }
}

FrameObservations VulkanFrontend::process(const FrameSet& frames, const KeypointsPerCamera* predicted_px) {
  const auto frame_start = Clock::now();
  const std::size_t num_cams = rig_.num_cameras();
  FrameStart frame = start_frame(frames, num_cams, calibrated_sizes_, image_sizes_);
  FrameObservations out = std::move(frame.observations);
  times_ = {};
  gpu_times_ = {};
  if (!frame.complete) {
    times_.total_ms = ms_since(frame_start);
    return out;
  }
  if (!resources_) {
    std::vector<Eigen::Vector2i> sizes;
    for (const Image16& image : frames.images) sizes.emplace_back(image.width(), image.height());
    with_remedy(frames.frame_index, frames.t_ns, [&] { allocate(sizes); });
  }
  frame_format_ = InputFormat::Gray16;
  with_remedy(frames.frame_index, frames.t_ns, [&] { run_frame(&frames, predicted_px); });
  out.cams = keypoints_;
  times_.total_ms = ms_since(frame_start);
  return out;
}

void VulkanFrontend::allocate_for_in_place() {
  if (resources_) return;
  const bool sized = calibrated_sizes_.size() == rig_.num_cameras() &&
                     std::all_of(calibrated_sizes_.begin(), calibrated_sizes_.end(),
                                 [](const Eigen::Vector2i& size) { return size.x() > 0 && size.y() > 0; });
  if (!sized) {
    throw make_error("vulkan frontend: input_images() needs the calibration's resolution of every camera "
                     "(or one frame processed first)");
  }
  allocate(calibrated_sizes_);
}

std::vector<ImageView<uint16_t>> VulkanFrontend::input_images() {
  allocate_for_in_place();
  return upload_views<uint16_t>(resources_->upload, resources_->layout, image_sizes_);
}

std::vector<ImageView<uint8_t>> VulkanFrontend::input_images8() {
  allocate_for_in_place();
  return upload_views<uint8_t>(resources_->upload, resources_->layout, image_sizes_);
}

FrameObservations VulkanFrontend::process_in_place(int64_t t_ns, std::size_t frame_index,
                                                   const KeypointsPerCamera* predicted_px, InputFormat format) {
  const auto frame_start = Clock::now();
  VKVIO_ENSURE(resources_ != nullptr, "process_in_place() before input_images(): nowhere to read frame {} from",
               frame_index);
  FrameObservations out;
  out.t_ns = t_ns;
  out.frame_index = frame_index;
  times_ = {};
  gpu_times_ = {};
  frame_format_ = format;
  if (format == InputFormat::Gray8 && !level0_from_upload()) {
    // The copy path moves 16-bit pixels: widen each camera's image in place, from its end (the
    // 8-bit image occupies the first half of the 16-bit one's room).
    for (std::size_t cam = 0; cam < image_sizes_.size(); ++cam) {
      std::byte* base = resources_->upload.mapped().data() + resources_->layout.level0_upload_offset_bytes(static_cast<int>(cam));
      const auto* narrow = reinterpret_cast<const uint8_t*>(base);
      auto* wide = reinterpret_cast<uint16_t*>(base);
      for (std::size_t i = static_cast<std::size_t>(image_sizes_[cam].x()) * static_cast<std::size_t>(image_sizes_[cam].y()); i-- > 0;) {
        wide[i] = static_cast<uint16_t>(narrow[i] << 8);
      }
    }
    frame_format_ = InputFormat::Gray16;
  }
  with_remedy(frame_index, t_ns, [&] { run_frame(nullptr, predicted_px); });
  out.cams = keypoints_;
  times_.total_ms = ms_since(frame_start);
  return out;
}

void VulkanFrontend::run_frame(const FrameSet* frames, const KeypointsPerCamera* predicted_px) {
  auto mark = Clock::now();
  write_inputs(frames, predicted_px);
  gpu_times_.host_inputs_ms = ms_since(mark);
  Resources& r = *resources_;
  if (matching_from_slots()) {
    mark = Clock::now();
    write_track_jobs(RecordPart::Whole);
    gpu::CommandRecorder* recorder = r.recorder.get();
    r.frame_timestamps = r.timestamps.get();
    if (tuning_.prerecord) {  // recorded on first use, then reused (the frame's data is all in buffers)
      Resources::Prerecorded& slot = r.prerecorded[static_cast<std::size_t>(
          (frame_format_ == InputFormat::Gray8 ? 4 : 0) + (has_previous_ ? 2 : 0) + parity_)];
      if (!slot.recorder) {
        slot.recorder = std::make_unique<gpu::CommandRecorder>(*context_);
        slot.recorder->set_spin_wait(spin_limit(tuning_));
        slot.timestamps = std::make_unique<gpu::TimestampQueries>(*context_, kStamps);
        record_frame(RecordPart::Whole, *slot.recorder, *slot.timestamps, gpu::CommandRecorder::Usage::Reusable);
      }
      recorder = slot.recorder.get();
      r.frame_timestamps = slot.timestamps.get();
    } else {
      record_frame(RecordPart::Whole, *recorder, *r.timestamps, gpu::CommandRecorder::Usage::OneTime);
    }
    gpu_times_.host_record_ms = ms_since(mark);
    mark = Clock::now();
    recorder->submit_and_wait();  // the one submit of the frame
    gpu_times_.host_submit_wait_ms = ms_since(mark);
  } else {
    // Reprojection guesses need the camera models: a second submit after the host computed them.
    mark = Clock::now();
    r.frame_timestamps = r.timestamps.get();
    write_track_jobs(RecordPart::UntilDetection);
    record_frame(RecordPart::UntilDetection, *r.recorder, *r.timestamps, gpu::CommandRecorder::Usage::OneTime);
    r.recorder->submit_and_wait();
    write_match_inputs();
    write_track_jobs(RecordPart::FromMatching);
    record_frame(RecordPart::FromMatching, *r.recorder, *r.timestamps, gpu::CommandRecorder::Usage::OneTime);
    r.recorder->submit_and_wait();
    gpu_times_.host_submit_wait_ms = ms_since(mark);
  }
  mark = Clock::now();
  read_results();
  gpu_times_.host_results_ms = ms_since(mark);

  gpu::TimestampQueries& ts = *r.frame_timestamps;
  ts.fetch();
  gpu_times_.upload_ms = ts.elapsed_ms(kStart, kUploaded);
  gpu_times_.pyramid_ms = ts.elapsed_ms(kUploaded, kPyramids);
  gpu_times_.tracking_ms = ts.elapsed_ms(kPyramids, kTracked);
  gpu_times_.detection_ms = ts.elapsed_ms(kTracked, kDetected) + ts.elapsed_ms(kMatched, kDetectedOthers);
  gpu_times_.matching_ms = ts.elapsed_ms(kDetected, kMatched);
  gpu_times_.readback_ms = ts.elapsed_ms(kDetectedOthers, kEnd);
  gpu_times_.total_ms = ts.elapsed_ms(kStart, kEnd);
  times_.pyramid_ms = gpu_times_.upload_ms + gpu_times_.pyramid_ms;
  times_.tracking_ms = gpu_times_.tracking_ms;
  times_.detection_ms = gpu_times_.detection_ms;
  times_.matching_ms = gpu_times_.matching_ms + gpu_times_.readback_ms;

  has_previous_ = true;
  parity_ ^= 1;
}

}  // namespace vkvio::frontend::vulkan
