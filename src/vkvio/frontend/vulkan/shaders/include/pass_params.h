// SPDX-License-Identifier: BSD-3-Clause
// Push-constant structs shared by the GLSL passes and their C++ recorders: defined once here, with
// the C++ side checking the sizes (32-bit scalars and arrays only, so std430 and C++ agree).
// A shader declares `layout(push_constant) uniform Push { XxxParams params; };`.
#ifndef VKVIO_PASS_PARAMS_H
#define VKVIO_PASS_PARAMS_H

#ifdef __cplusplus
#include <cstdint>
namespace vkvio::frontend::vulkan {
using uint = uint32_t;
#endif

/// One pyramid reduction step of one camera: level l+1 (dst) from level l (src), both in the atlas.
/// PyramidPass keeps a table of these (per atlas base, level and camera) in device memory.
struct PyramidParams {
  uint src_offset;  ///< element offset of the source level in the atlas
  uint src_width;
  uint src_height;
  uint dst_offset;
  uint dst_width;
  uint dst_height;
  uint upload_offset;  ///< level 1 only: this camera's level 0 in the upload buffer, in 16-bit elements
                       ///< (8-bit images start at the same byte: 2 · upload_offset)
  uint unused;
};

/// The push constants of one pyramid dispatch (all cameras of one level, or every level of them with
/// fused_pyramid.comp: camera = gl_WorkGroupID.z).
struct PyramidPush {
  uint first_entry;         ///< table entry of camera 0 (or of the one camera dispatched)
  uint level0_from_upload;  ///< 1 / 2: read level 0 (16 / 8-bit pixels) from the upload buffer, write it into the atlas
  uint seed_words;          ///< words copied from the upload buffer into the occupancy buffer (0 = none)
  uint seed_first_word;     ///< first of them, in upload words
  uint level_stride;        ///< fused_pyramid.comp: table entries between a camera's levels (the cameras)
};

/// Grid FAST detection on level 0 of one camera.
struct DetectParams {
  uint image_offset;  ///< element offset of level 0 in the atlas
  uint width;
  uint height;
  uint x_start;  ///< grid origin (Basalt: (w mod C) / 2)
  uint y_start;
  uint rows;  ///< cells per column; cell index = column * rows + row
  uint num_cells;
  uint min_threshold;  ///< the last FAST threshold of the sequence
  uint border_px;
  uint num_masks;
  uint mask_offset;       ///< first mask rect of this camera in the mask buffer
  uint occupancy_offset;  ///< first cell of this camera in the occupancy buffer
  uint output_offset;     ///< first detection slot of this camera
  float safe_radius_px;   ///< 0 = off
  // Several cameras of equal size in one dispatch: camera j = gl_WorkGroupID.y adds j times these
  // to the offsets above (all 0 for one camera).
  uint camera_image_step;   ///< atlas elements between the cameras' level 0
  uint camera_cell_step;    ///< occupancy cells between the cameras
  uint camera_output_step;  ///< detection slots between the cameras
  uint camera_mask_step;    ///< mask rects between the cameras (each camera's list padded to the same length)
};

/// KLT tracking (temporal and cross-camera) of a list of points: one job. A dispatch runs several
/// jobs (e.g. every camera's temporal tracking) read from a job buffer, job i taking workgroups
/// [first_group, first_group + num_points) of it. A pyramid's levels follow its level 0 in the
/// atlas, each starting at a multiple of 64 elements (PyramidAtlas).
struct TrackParams {
  uint ref_offset;  ///< element offset of level 0 of the reference pyramid in the atlas
  uint tgt_offset;  ///< same for the target pyramid
  uint width0;      ///< reference level-0 size (every level is (w0 >> l) × (h0 >> l))
  uint height0;
  uint tgt_width0;
  uint tgt_height0;
  uint num_points;
  uint top_level;  ///< coarsest level used
  uint max_iterations;
  uint input_mode;      ///< 0: TrackInput list; 1: detection slots (ref = guess = detected pixel)
  uint input_offset;    ///< first input element
  uint output_offset;   ///< first output element
  uint mark_occupancy;  ///< 1: accepted points mark their cell of the target camera's grid
  uint occupancy_offset;
  uint grid_x_start;
  uint grid_y_start;
  uint grid_cell_px;
  uint grid_cols;
  uint grid_rows;
  uint tgt_mask_offset;  ///< results (and, in input mode 1, guesses) inside these rects are rejected
  uint tgt_num_masks;
  float max_recovered_dist2;
  uint first_group;  ///< first workgroup of this job in its dispatch
  uint copy_slots;   ///< input mode 1: also copy each slot read into the slot copy buffer (same index)
};

/// The push constants of one tracking dispatch: jobs [first_job, first_job + num_jobs) of the job buffer.
struct TrackPush {
  uint first_job;
  uint num_jobs;
};

#ifdef __cplusplus
}  // namespace vkvio::frontend::vulkan
#endif

#endif
