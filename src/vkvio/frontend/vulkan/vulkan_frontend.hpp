// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan compute frontend: the CPU reference's semantics (cpu_frontend.hpp) with every stage
// on the GPU. Per frame the host writes the images (or the caller decoded them there in place), the
// previous keypoints, the tracking jobs and their workgroup counts into one upload buffer, and
// submits ONE command buffer, recorded once per frame kind and reused (pyramids, level 1 reading
// 8-bit level 0 straight from the upload buffer, 16-bit level 0 copied in by DMA → temporal
// tracking of every camera → cam0 detection → matching of the new cam0 points into every other
// camera → non-overlap detection in the other cameras; every result is written straight into host-cached readback
// memory, with no copy at the end), one dispatch per stage for all cameras, separated by pipeline barriers, and polls
// one fence. Ids are then given on the host in the CPU frontend's order, and the epipolar check runs on the host (a few
// hundred 3-vector dot products: a GPU pass would cost more in barriers than it saves). Exception: with reprojection
// matching guesses (REPROJ_FIXED_DEPTH / REPROJ_AVG_DEPTH) the host computes the guesses with the camera models between
// two submits, after cam0's detection (recorded anew each frame). VulkanTuning switches each speed-up off.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_contract.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"
#include "vkvio/frontend/nonoverlap_cells.hpp"
#include "vkvio/frontend/rig_geometry.hpp"
#include "vkvio/frontend/vulkan/frame_state.hpp"
#include "vkvio/frontend/vulkan/gpu_stage_times.hpp"
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"
#include "vkvio/frontend/vulkan/vulkan_tuning.hpp"
#include "vkvio/gpu/context.hpp"

namespace vkvio::gpu {
class CommandRecorder;
}

namespace vkvio::frontend::vulkan {

struct FrameLayout;
struct FrameResources;
class UploadWriter;
class FrameRecorder;
class ResultReader;
class KeepWarm;

class VulkanFrontend final : public Frontend {
 public:
  /// Picks the device per `device_options` (index or name substring; when empty, the config's
  /// vulkan_device; "" = best). Throws
  /// vkvio::Error for a bad config field, an unusable calibration or a GPU lacking a feature.
  VulkanFrontend(FrontendConfig config, const camera::Calibration& calibration,
                 const gpu::ContextOptions& device_options = {}, const VulkanTuning& tuning = {});
  ~VulkanFrontend() override;

  /// Copies the frame's images into the frontend's upload memory (as 8-bit pixels while they hold
  /// 8-bit content: VulkanTuning::narrow_8bit_input), then runs the frame.
  FrameObservations process(const FrameSet& frames, const KeypointsPerCamera* predicted_px = nullptr) override;

  /// Zero-copy input: where the next frame's level-0 images are read from (the frontend's upload
  /// memory), one view per camera of the sequence's size (row-major, stride = width). Write (e.g.
  /// decode) the images there, then call process_in_place(), which copies nothing. The first call
  /// allocates the GPU resources from the calibration's resolutions (or those of a frame processed
  /// before). The views stay valid for the frontend's life; the memory is read during the call.
  [[nodiscard]] std::vector<ImageView<uint16_t>> input_images();
  /// The same memory for 8-bit images (one byte per pixel, stride = width), for cameras and decoders
  /// that deliver 8 bits: the GPU then reads half the bytes. Call process_in_place(..., Gray8).
  [[nodiscard]] std::vector<ImageView<uint8_t>> input_images8();
  /// process() for images already written into input_images() (Gray16) or input_images8() (Gray8),
  /// every camera's (no "missing image").
  FrameObservations process_in_place(int64_t t_ns, std::size_t frame_index,
                                     const KeypointsPerCamera* predicted_px = nullptr,
                                     InputFormat format = InputFormat::Gray16);
  [[nodiscard]] const FrontendStageTimes& last_times() const override { return times_; }
  [[nodiscard]] std::string name() const override { return "vulkan"; }

  void set_depth_guess_m(double depth_m) override;
  [[nodiscard]] std::string device_name() const override { return device_info().name; }
  [[nodiscard]] const GpuStageTimes& last_gpu_times() const { return gpu_times_; }
  [[nodiscard]] std::vector<std::pair<std::string, double>> host_step_means_ms() const override {
    return host_totals_.means_ms();
  }
  /// The level-0 pixel format the GPU read in the last frame (process(): Gray8 for narrowed 8-bit content).
  [[nodiscard]] InputFormat last_input_format() const { return state_.format; }
  [[nodiscard]] const gpu::DeviceInfo& device_info() const { return context_->info(); }
  [[nodiscard]] TrackReduction reduction() const { return reduction_; }
  [[nodiscard]] int validation_message_count() const { return context_->validation_message_count(); }
  [[nodiscard]] const FrontendConfig& config() const { return config_; }
  [[nodiscard]] const VulkanTuning& tuning() const { return tuning_; }
  /// Keep-warm dispatches submitted so far (0 without config.vulkan_keep_warm).
  [[nodiscard]] uint64_t keep_warm_dispatches() const;

 private:
  /// Makes the layout and every GPU object for the sequence's image sizes (once).
  void allocate(const std::vector<Eigen::Vector2i>& image_sizes);
  /// After allocate(): every frame kind's command buffer recorded, the first kinds run once on
  /// blank inputs (VulkanTuning::prepare_at_construction).
  void prepare();
  /// Allocates for in-place input from the calibration's resolutions, unless already allocated.
  void allocate_for_in_place();
  /// Everything of a frame after its checks; `frames` = nullptr: the images are already in place.
  void run_frame(const FrameSet* frames, const KeypointsPerCamera* predicted_px);
  /// The frame in one submit (same-pixel matching guesses), its command buffer reused per frame kind.
  void submit_whole_frame();
  /// Reprojection guesses need the camera models: two submits, the host computing them in between.
  void submit_split_frame();
  /// Submits and waits, adding both host times to gpu_times_.
  void submit_and_time(gpu::CommandRecorder& recorder);
  [[nodiscard]] const std::vector<uint8_t>& nonoverlap_cells(std::size_t cam);

  FrontendConfig config_;
  VulkanTuning tuning_;
  RigGeometry rig_;
  std::unique_ptr<gpu::Context> context_;
  std::vector<Eigen::Vector2i> calibrated_sizes_;
  TrackReduction reduction_;
  // Allocated once, for the sequence's image sizes (allocate()).
  std::unique_ptr<FrameLayout> layout_;
  std::unique_ptr<FrameResources> resources_;
  std::unique_ptr<UploadWriter> writer_;
  std::unique_ptr<FrameRecorder> recorder_;
  std::unique_ptr<ResultReader> reader_;
  std::unique_ptr<KeepWarm> keep_warm_;  ///< with config.vulkan_keep_warm
  FrameState state_;
  KeypointsPerCamera keypoints_;  ///< per camera, ascending id
  KeypointIdAllocator ids_;
  DepthGuess depth_guess_;
  std::vector<Eigen::Vector2i> sequence_sizes_;  ///< of the first complete frame; empty before it
  /// process() met a frame with 16-bit content: later frames are copied as they are, not narrowed first.
  bool wide_input_seen_ = false;
  NonOverlapCells nonoverlap_;
  FrontendStageTimes times_;
  GpuStageTimes gpu_times_;
  HostStepTotals host_totals_;  ///< of every complete frame
};

}  // namespace vkvio::frontend::vulkan
