// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_contract.hpp"
#include "vkvio/frontend/patch_pattern.hpp"
#include "vkvio/frontend/vulkan/environment_remedy.hpp"
#include "vkvio/frontend/vulkan/frame_layout.hpp"
#include "vkvio/frontend/vulkan/frame_recorder.hpp"
#include "vkvio/frontend/vulkan/frame_resources.hpp"
#include "vkvio/frontend/vulkan/keep_warm.hpp"
#include "vkvio/frontend/vulkan/result_reader.hpp"
#include "vkvio/frontend/vulkan/upload_writer.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::frontend::vulkan {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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

// The queue is the frame's alone between frame_begins() and frame_ends() (no keep-warm submit).
class FrameOnQueue {
 public:
  explicit FrameOnQueue(KeepWarm* keep_warm) : keep_warm_(keep_warm) {
    if (keep_warm_ != nullptr) keep_warm_->frame_begins();
  }
  FrameOnQueue(const FrameOnQueue&) = delete;
  FrameOnQueue& operator=(const FrameOnQueue&) = delete;
  ~FrameOnQueue() {
    if (keep_warm_ != nullptr) keep_warm_->frame_ends();
  }

 private:
  KeepWarm* keep_warm_;
};

bool all_sized(const std::vector<Eigen::Vector2i>& sizes, std::size_t num_cameras) {
  return sizes.size() == num_cameras && std::all_of(sizes.begin(), sizes.end(), [](const Eigen::Vector2i& size) {
           return size.x() > 0 && size.y() > 0;
         });
}

// Every camera's level 0 in the upload buffer as an image of `Pixel`s; an 8-bit image starts where
// the camera's 16-bit one would (the pyramid shader knows that offset).
template <typename Pixel>
std::vector<ImageView<Pixel>> upload_views(const gpu::Buffer& upload, const FrameLayout& layout) {
  std::vector<ImageView<Pixel>> views;
  for (int cam = 0; cam < layout.num_cameras(); ++cam) {
    auto* data = reinterpret_cast<Pixel*>(upload.mapped().data() + layout.atlas.level0_upload_offset_bytes(cam));
    const Eigen::Vector2i& size = layout.image_sizes[static_cast<std::size_t>(cam)];
    views.push_back({data, size.x(), size.y(), size.x()});
  }
  return views;
}

}  // namespace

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
  if (tuning_.prepare_at_construction && all_sized(calibrated_sizes_, rig_.num_cameras())) {
    try {
      allocate(calibrated_sizes_);
    } catch (const Error&) {
      // What cannot be allocated for this device and config (cells too large for its shared memory,
      // GPU memory) is reported by the first frame, as without preparation: start unallocated.
      layout_.reset(), resources_.reset(), writer_.reset(), recorder_.reset(), reader_.reset();
    }
  }
  if (config_.vulkan_keep_warm) keep_warm_ = std::make_unique<KeepWarm>(*context_, tuning_.keep_warm);
}

VulkanFrontend::~VulkanFrontend() = default;

uint64_t VulkanFrontend::keep_warm_dispatches() const { return keep_warm_ ? keep_warm_->dispatches() : 0; }

void VulkanFrontend::set_depth_guess_m(double depth_m) { depth_guess_.set(depth_m); }

const std::vector<uint8_t>& VulkanFrontend::nonoverlap_cells(std::size_t cam) {
  return nonoverlap_.cells(cam, depth_guess_.nonoverlap_depth_m(config_), rig_, layout_->grids,
                           layout_->image_sizes[0]);
}

void VulkanFrontend::allocate(const std::vector<Eigen::Vector2i>& image_sizes) {
  auto layout = std::make_unique<FrameLayout>(make_frame_layout(image_sizes, config_));
  auto resources = std::make_unique<FrameResources>(*context_, *layout, config_, reduction_, tuning_);
  writer_ = std::make_unique<UploadWriter>(*layout, config_, tuning_, resources->upload);
  recorder_ = std::make_unique<FrameRecorder>(*layout, *resources, config_, tuning_);
  reader_ = std::make_unique<ResultReader>(*layout, config_, rig_, resources->readback);
  layout_ = std::move(layout);
  resources_ = std::move(resources);
  if (tuning_.prepare_at_construction) prepare();
}

void VulkanFrontend::prepare() {
  const FrameOnQueue on_queue(keep_warm_.get());
  // Blank inputs: zero images detect nothing and no point is tracked; every later frame rewrites
  // what it reads, so nothing of this reaches a result.
  std::memset(resources_->upload.mapped().data(), 0, layout_->upload_bytes);
  const auto num_cams = static_cast<std::size_t>(layout_->num_cameras());
  FrameState blank;
  blank.num_inputs.assign(num_cams, 0);
  blank.track_sources.assign(num_cams, {});
  blank.match_sources.assign(num_cams, {});
  const bool reused = tuning_.prerecord && config_.matching_guess == MatchingGuess::SamePixel;
  std::vector<InputFormat> formats = {InputFormat::Gray16};
  if (recorder_->level0_from_upload(InputFormat::Gray8)) formats.push_back(InputFormat::Gray8);
  // The first frame (no previous one, parity 0) and the second (parity 1) of each format run once,
  // so that their pipelines and memory have been used (process() sends 8-bit content as Gray8);
  // the others are recorded only.
  for (const InputFormat format : formats) {
    for (const bool has_previous : {false, true}) {
      for (const int parity : {0, 1}) {
        blank.format = format, blank.has_previous = has_previous, blank.parity = parity;
        const bool run = has_previous == (parity == 1);
        if (!reused && !run) continue;
        writer_->write_track_jobs(RecordPart::Whole, blank);
        FrameResources::Recording* recording = &resources_->one_time;
        if (reused) {
          recording = &resources_->prerecorded[FrameResources::prerecorded_slot(format, has_previous, parity)];
          *recording = FrameResources::make_recording(*context_, tuning_);
          recorder_->record(RecordPart::Whole, blank, *recording->recorder, *recording->timestamps,
                            gpu::CommandRecorder::Usage::Reusable);
        } else {
          recorder_->record(RecordPart::Whole, blank, *recording->recorder, *recording->timestamps,
                            gpu::CommandRecorder::Usage::OneTime);
        }
        if (run) recording->recorder->submit_and_wait();
      }
    }
  }
}

FrameObservations VulkanFrontend::process(const FrameSet& frames, const KeypointsPerCamera* predicted_px) {
  const auto frame_start = Clock::now();
  const std::size_t num_cams = rig_.num_cameras();
  // The shared contract (frontend_contract.hpp): the calibration's sizes on the first frame, the
  // sequence's after it.
  FrameStart frame = start_frame(frames, num_cams, calibrated_sizes_, sequence_sizes_);
  FrameObservations out = std::move(frame.observations);
  times_ = {};
  gpu_times_ = {};
  gpu_times_.host_checks_ms = ms_since(frame_start);
  if (!frame.complete) {
    times_.total_ms = ms_since(frame_start);
    return out;
  }
  if (!resources_) {
    std::vector<Eigen::Vector2i> sizes;
    for (const Image16& image : frames.images) sizes.emplace_back(image.width(), image.height());
    with_remedy(frames.frame_index, frames.t_ns, [&] { allocate(sizes); });
  }
  if (sequence_sizes_.empty()) sequence_sizes_ = layout_->image_sizes;
  for (std::size_t cam = 0; cam < num_cams; ++cam) {  // resources sized from the calibration: the same
    VKVIO_ENSURE(frames.images[cam].width() == layout_->image_sizes[cam].x() &&
                     frames.images[cam].height() == layout_->image_sizes[cam].y(),
                 "camera {} frame {}x{}, resources {}x{}", cam, frames.images[cam].width(), frames.images[cam].height(),
                 layout_->image_sizes[cam].x(), layout_->image_sizes[cam].y());
  }
  with_remedy(frames.frame_index, frames.t_ns, [&] { run_frame(&frames, predicted_px); });
  const auto output_start = Clock::now();
  out.cams = keypoints_;
  gpu_times_.host_output_ms = ms_since(output_start);
  times_.total_ms = ms_since(frame_start);
  host_totals_.add(gpu_times_, times_.total_ms);
  return out;
}

void VulkanFrontend::allocate_for_in_place() {
  if (resources_) return;
  if (!all_sized(calibrated_sizes_, rig_.num_cameras())) {
    throw make_error(
        "vulkan frontend: input_images() needs the calibration's resolution of every camera "
        "(or one frame processed first)");
  }
  allocate(calibrated_sizes_);
}

std::vector<ImageView<uint16_t>> VulkanFrontend::input_images() {
  allocate_for_in_place();
  return upload_views<uint16_t>(resources_->upload, *layout_);
}

std::vector<ImageView<uint8_t>> VulkanFrontend::input_images8() {
  allocate_for_in_place();
  return upload_views<uint8_t>(resources_->upload, *layout_);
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
  state_.format = format;
  if (format == InputFormat::Gray8 && !recorder_->level0_from_upload(format)) {
    const auto widen_start = Clock::now();
    writer_->widen_8bit_images();  // the copy path moves 16-bit pixels
    state_.format = InputFormat::Gray16;
    gpu_times_.host_images_ms = ms_since(widen_start);
  }
  with_remedy(frame_index, t_ns, [&] { run_frame(nullptr, predicted_px); });
  const auto output_start = Clock::now();
  out.cams = keypoints_;
  gpu_times_.host_output_ms = ms_since(output_start);
  times_.total_ms = ms_since(frame_start);
  host_totals_.add(gpu_times_, times_.total_ms);
  return out;
}

void VulkanFrontend::submit_whole_frame() {
  auto mark = Clock::now();
  writer_->write_track_jobs(RecordPart::Whole, state_);
  FrameResources& r = *resources_;
  FrameResources::Recording* recording = &r.one_time;
  if (tuning_.prerecord) {  // recorded on first use, then reused (the frame's data is all in buffers)
    FrameResources::Recording& slot =
        r.prerecorded[FrameResources::prerecorded_slot(state_.format, state_.has_previous, state_.parity)];
    if (!slot.recorder) {
      slot = FrameResources::make_recording(*context_, tuning_);
      recorder_->record(RecordPart::Whole, state_, *slot.recorder, *slot.timestamps,
                        gpu::CommandRecorder::Usage::Reusable);
    }
    recording = &slot;
  } else {
    recorder_->record(RecordPart::Whole, state_, *recording->recorder, *recording->timestamps,
                      gpu::CommandRecorder::Usage::OneTime);
  }
  state_.timestamps = recording->timestamps.get();
  state_.others_detected_first = recorder_->others_detected_first(RecordPart::Whole);
  gpu_times_.host_record_ms = ms_since(mark);
  gpu_times_.dispatches = recording->recorder->recorded_dispatches();
  gpu_times_.barriers = recording->recorder->recorded_barriers();
  mark = Clock::now();
  recording->recorder->submit();  // the one submit of the frame
  gpu_times_.host_submit_ms = ms_since(mark);
  mark = Clock::now();
  recording->recorder->wait();
  gpu_times_.host_wait_ms = ms_since(mark);
  gpu_times_.host_submit_wait_ms = gpu_times_.host_submit_ms + gpu_times_.host_wait_ms;
}

void VulkanFrontend::submit_split_frame() {
  const auto start = Clock::now();
  FrameResources::Recording& recording = resources_->one_time;
  state_.timestamps = recording.timestamps.get();
  state_.others_detected_first = false;
  writer_->write_track_jobs(RecordPart::UntilDetection, state_);
  recorder_->record(RecordPart::UntilDetection, state_, *recording.recorder, *recording.timestamps,
                    gpu::CommandRecorder::Usage::OneTime);
  gpu_times_.dispatches = recording.recorder->recorded_dispatches();
  gpu_times_.barriers = recording.recorder->recorded_barriers();
  submit_and_time(*recording.recorder);
  const double depth_m = depth_guess_.matching_depth_m(config_);
  writer_->write_match_inputs(resources_->readback, rig_, depth_m, state_);
  writer_->write_track_jobs(RecordPart::FromMatching, state_);
  recorder_->record(RecordPart::FromMatching, state_, *recording.recorder, *recording.timestamps,
                    gpu::CommandRecorder::Usage::OneTime);
  gpu_times_.dispatches += recording.recorder->recorded_dispatches();
  gpu_times_.barriers += recording.recorder->recorded_barriers();
  submit_and_time(*recording.recorder);
  gpu_times_.host_submit_wait_ms = gpu_times_.host_submit_ms + gpu_times_.host_wait_ms;
  // The rest of the two submits' time: recording, and the match inputs between them.
  gpu_times_.host_record_ms = ms_since(start) - gpu_times_.host_submit_wait_ms;
}

void VulkanFrontend::submit_and_time(gpu::CommandRecorder& recorder) {
  auto mark = Clock::now();
  recorder.submit();
  gpu_times_.host_submit_ms += ms_since(mark);
  mark = Clock::now();
  recorder.wait();
  gpu_times_.host_wait_ms += ms_since(mark);
}

void VulkanFrontend::run_frame(const FrameSet* frames, const KeypointsPerCamera* predicted_px) {
  auto mark = Clock::now();
  if (frames != nullptr) {  // else the caller wrote them in place, in state_.format
    const bool try_8bit =
        tuning_.narrow_8bit_input && !wide_input_seen_ && recorder_->level0_from_upload(InputFormat::Gray8);
    state_.format = writer_->write_images(*frames, try_8bit);
    wide_input_seen_ = wide_input_seen_ || (try_8bit && state_.format == InputFormat::Gray16);
    gpu_times_.host_images_ms = ms_since(mark);
  }
  mark = Clock::now();
  writer_->write_track_inputs(state_, keypoints_, predicted_px);
  gpu_times_.host_track_inputs_ms = ms_since(mark);
  mark = Clock::now();
  writer_->write_occupancy_seeds(
      [this](std::size_t cam) -> const std::vector<uint8_t>& { return nonoverlap_cells(cam); });
  gpu_times_.host_seeds_ms = ms_since(mark);
  gpu_times_.host_inputs_ms = gpu_times_.host_images_ms + gpu_times_.host_track_inputs_ms + gpu_times_.host_seeds_ms;
  {
    const FrameOnQueue on_queue(keep_warm_.get());
    if (config_.matching_guess == MatchingGuess::SamePixel) {
      submit_whole_frame();
    } else {
      submit_split_frame();
    }
  }
  mark = Clock::now();
  reader_->read(state_, keypoints_, ids_);
  gpu_times_.host_read_ms = ms_since(mark);
  mark = Clock::now();
  reader_->filter(keypoints_);
  gpu_times_.host_filter_ms = ms_since(mark);
  gpu_times_.host_results_ms = gpu_times_.host_read_ms + gpu_times_.host_filter_ms;

  mark = Clock::now();
  read_gpu_stage_times(*state_.timestamps, gpu_times_);
  add_to_stage_times(gpu_times_, times_);
  gpu_times_.host_timestamps_ms = ms_since(mark);
  state_.advance();
}

}  // namespace vkvio::frontend::vulkan
