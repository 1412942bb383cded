// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan compute frontend: the CPU reference's semantics (cpu_frontend.hpp) with every stage
// on the GPU. Per frame the host writes the images (or the caller decoded them there in place), the
// previous keypoints, the tracking jobs and their workgroup counts into one upload buffer, and
// submits ONE command buffer, recorded once per frame kind and reused (pyramids, level 1 reading
// 8-bit level 0 straight from the upload buffer, 16-bit level 0 copied in by DMA → temporal
// tracking of every camera → cam0 detection → matching of the new cam0 points into every other
// camera → non-overlap detection in the other cameras; every result is written straight into host-cached readback memory, with no copy at the
// end), one dispatch per stage for all cameras, separated by pipeline barriers,
// and polls one fence. Ids are then given on the host in the CPU frontend's order, and the
// epipolar check runs on the host (a few hundred 3-vector dot products: a GPU pass would cost more
// in barriers than it saves). Exception: with reprojection matching guesses (REPROJ_FIXED_DEPTH /
// REPROJ_AVG_DEPTH) the host computes the guesses with the camera models between two submits,
// after cam0's detection (recorded anew each frame). VulkanTuning switches each speed-up off.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_contract.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"
#include "vkvio/frontend/nonoverlap_cells.hpp"
#include "vkvio/frontend/rig_geometry.hpp"
#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"
#include "vkvio/frontend/vulkan/pyramid_atlas.hpp"
#include "vkvio/frontend/vulkan/pyramid_pass.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/timestamp_queries.hpp"

namespace vkvio::frontend::vulkan {

/// GPU stage times of the last frame (timestamps), milliseconds.
struct GpuStageTimes {
  double upload_ms = 0;     ///< image and occupancy copies
  double pyramid_ms = 0;
  double tracking_ms = 0;
  double detection_ms = 0;  ///< cam0 plus non-overlap detection
  double matching_ms = 0;
  double readback_ms = 0;   ///< result copy into host memory
  double total_ms = 0;      ///< first to last timestamp
  // Host side of the same frame (steady clock), to see where the wall time goes.
  double host_inputs_ms = 0;   ///< image memcpy + track inputs + occupancy seeds
  double host_record_ms = 0;   ///< command buffer recording
  double host_submit_wait_ms = 0;  ///< submit + fence wait (includes the GPU time)
  double host_results_ms = 0;  ///< reading results, ids, epipolar check
};

/// Speed switches of the Vulkan frontend, none of which changes a result: all on by default; the
/// benchmark turns each off (--no-…) so that one run measures what each contributes.
struct VulkanTuning {
  /// Poll the frame's fence this long before blocking on it (0 = block at once): a blocking wait
  /// pays the driver's wake-up latency, most of a short frame's time and spread.
  double spin_wait_ms = 2.0;
  /// One dispatch per pyramid level, one for every camera's temporal tracking, one for the matching
  /// into every other camera and one for the non-overlap detection of cameras ≥ 1 (of one size);
  /// else one dispatch per camera each.
  bool batch_cameras = true;
  /// The level-1 pyramid dispatch reads level 0 straight from the host-written upload buffer and
  /// writes it into the atlas (and copies the occupancy seeds): no upload copy and no barrier for it.
  bool level0_from_upload = true;
  /// ... for 16-bit level-0 pixels too. Off by default: a DMA copy of 16-bit images plus its barrier
  /// beat the level-1 dispatch reading them across PCIe at 2×1440×1080 in every run (H100 0.98 vs
  /// 1.16 ms, H200 0.68 vs 0.81 ms per frame with copied input), and was within run-to-run noise
  /// (±0.02 ms) at EuRoC size. 8-bit pixels are still read there (half the bytes, widened on the
  /// GPU): the copy path would have to widen them on the host first.
  bool level0_from_upload_16bit = false;
  /// Record each frame kind's command buffer once (per atlas parity, first frame or not) and reuse
  /// it: the tracking dispatches read their workgroup counts from a host-written indirect buffer.
  /// (Frames with reprojection matching guesses are split in two submits and recorded anew.)
  bool prerecord = true;
  /// Results are written straight into the host-cached readback memory, with no copy command (and
  /// no barrier for one) at the end of the frame: tracks, matches and the other cameras' detection
  /// slots by the passes that make them (no later pass reads them), cam0's slots by the matching
  /// pass that reads them anyway.
  bool results_to_host = true;
  /// GPU timestamps between the stages (GpuStageTimes); off, the frame has no timestamp writes
  /// and every GPU stage time reads 0.
  bool gpu_timestamps = true;
};

/// Pixel format of images written in place (VulkanFrontend::input_images / input_images8).
enum class InputFormat {
  Gray16,  ///< Basalt's 16-bit pixels
  Gray8,   ///< 8-bit pixels, taken as v << 8 (what Basalt makes of 8-bit images): half the bytes to move
};

class VulkanFrontend final : public Frontend {
 public:
  /// Picks the device per `device_options` (index or name substring; when empty, the config's
  /// vulkan_device; "" = best). Throws
  /// vkvio::Error for a bad config field, an unusable calibration or a GPU lacking a feature.
  VulkanFrontend(FrontendConfig config, const camera::Calibration& calibration,
                 const gpu::ContextOptions& device_options = {}, const VulkanTuning& tuning = {});
  ~VulkanFrontend() override;

  /// Copies the frame's images into the frontend's upload memory, then runs the frame.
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
  [[nodiscard]] const gpu::DeviceInfo& device_info() const { return context_->info(); }
  [[nodiscard]] TrackReduction reduction() const { return reduction_; }
  [[nodiscard]] int validation_message_count() const { return context_->validation_message_count(); }
  [[nodiscard]] const FrontendConfig& config() const { return config_; }
  [[nodiscard]] const VulkanTuning& tuning() const { return tuning_; }

 private:
  struct Resources;
  void allocate(const std::vector<Eigen::Vector2i>& image_sizes);
  /// Allocates for in-place input from the calibration's resolutions, unless already allocated.
  void allocate_for_in_place();
  /// Everything of a frame after its checks; `frames` = nullptr: the images are already in place.
  void run_frame(const FrameSet* frames, const KeypointsPerCamera* predicted_px);
  void write_inputs(const FrameSet* frames, const KeypointsPerCamera* predicted_px);
  /// Whole: the frame in one command buffer. With reprojection guesses the frame is split after
  /// cam0's detection (UntilDetection, then FromMatching) so that the host can compute them.
  enum class RecordPart { Whole, UntilDetection, FromMatching };
  void record_frame(RecordPart part, gpu::CommandRecorder& recorder, gpu::TimestampQueries& timestamps,
                    gpu::CommandRecorder::Usage usage);
  /// The tracking jobs of the frame (temporal, then matching) into the upload buffer.
  void write_track_jobs(RecordPart part);
  void record_tracking(gpu::CommandRecorder& recorder, uint32_t first_job, uint32_t num_jobs, uint32_t total_groups,
                       const std::vector<uint32_t>& groups_per_job);
  [[nodiscard]] TrackParams track_job(int ref_cam, int tgt_cam, uint32_t ref_base, uint32_t tgt_base) const;
  [[nodiscard]] DetectParams detect_job(int cam) const;
  void write_match_inputs();
  /// Whether this frame's level 1 reads level 0 from the upload buffer (per its pixel format).
  [[nodiscard]] bool level0_from_upload() const {
    const bool wanted =
        tuning_.level0_from_upload && (frame_format_ == InputFormat::Gray8 || tuning_.level0_from_upload_16bit);
    return wanted && PyramidPass::can_read_level0_from_upload(resources_layout());
  }
  [[nodiscard]] const PyramidAtlas& resources_layout() const;
  /// Whether cam0's detection writes its slots straight into readback memory (results_to_host).
  [[nodiscard]] bool cam0_slots_to_host(RecordPart part) const;
  [[nodiscard]] bool matching_from_slots() const { return config_.matching_guess == MatchingGuess::SamePixel; }
  void read_results();
  [[nodiscard]] bool masked(std::size_t cam, const Eigen::Vector2f& px) const;
  const std::vector<uint8_t>& nonoverlap_cells(std::size_t cam);

  FrontendConfig config_;
  VulkanTuning tuning_;
  RigGeometry rig_;
  std::unique_ptr<gpu::Context> context_;
  std::vector<Eigen::Vector2i> calibrated_sizes_;
  TrackReduction reduction_;
  std::unique_ptr<Resources> resources_;
  KeypointsPerCamera keypoints_;  ///< per camera, ascending id
  KeypointIdAllocator ids_;
  std::vector<CellGrid> grids_;
  std::vector<Eigen::Vector2i> image_sizes_;
  DepthGuess depth_guess_;
  NonOverlapCells nonoverlap_;
  bool has_previous_ = false;
  int parity_ = 0;  ///< which half of the atlas holds the current frame's pyramids
  InputFormat frame_format_ = InputFormat::Gray16;  ///< of the upload buffer's images this frame
  /// Per camera, for each uploaded track input, the index of its keypoint in keypoints_[cam].
  std::vector<std::vector<uint32_t>> track_sources_;
  /// Per camera ≥ 1, for each uploaded match input (reprojection guesses), its cam0 detection slot.
  std::vector<std::vector<uint32_t>> match_sources_;
  /// The frame's image memcpy, cut into 64 KiB pieces copied in parallel (kept to avoid reallocating).
  struct UploadPiece {
    const std::byte* source;
    std::byte* destination;
    std::size_t bytes;
  };
  std::vector<UploadPiece> upload_pieces_;
  FrontendStageTimes times_;
  GpuStageTimes gpu_times_;
};

}  // namespace vkvio::frontend::vulkan
