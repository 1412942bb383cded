// SPDX-License-Identifier: BSD-3-Clause
// One pyramid reduction step (spec A.3) of every camera at once, bit-exact with the CPU reference:
// level l+1 (c, r) = (Σ_ij w_i w_j L_l(refl(2c+i), refl(2r+j)) + 128) >> 8, w = [1 4 6 4 1],
// reflect-101 borders. A workgroup of S × R invocations writes an S × R output tile of camera
// gl_WorkGroupID.z (the dispatch covers the largest camera; tiles outside a smaller one exit). It
// loads the (2R+3) × (2S+3) source pixels the tile needs into shared memory once, runs the
// horizontal pass over them (S sums per row), then each invocation runs the vertical pass for its
// pixel. Integer sums, so the pass order does not matter.
// Level 1 can read level 0 straight from the host-written upload buffer (no copy into the atlas
// and no barrier before it): each tile then also writes the level-0 pixels it owns into the atlas
// (tile (i, j) owns [2Si, 2S(i+1)) × [2Rj, 2R(j+1)), the last tile of a row or column up to the
// image edge, so every level-0 pixel is written exactly once), and the dispatch also copies the
// frame's occupancy seeds from the upload buffer. The upload buffer may hold 8-bit level-0 pixels
// (widened here as v << 8).
#version 450
#extension GL_EXT_shader_16bit_storage : require
#include "pass_params.h"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 0) const uint kTileWidth = 8;   // S: one subgroup per tile row
layout(constant_id = 1) const uint kTileHeight = 8;  // R
const uint kSourceRows = 2 * kTileHeight + 3;
const uint kSourceCols = 2 * kTileWidth + 3;
const uint kSourceCount = kSourceRows * kSourceCols;
const uint kLoadsPerInvocation = (kSourceCount + kTileWidth * kTileHeight - 1) / (kTileWidth * kTileHeight);

layout(push_constant) uniform Push { PyramidPush push; };
layout(std430, set = 0, binding = 0) buffer Atlas { uint16_t atlas[]; };
layout(std430, set = 0, binding = 1) readonly buffer Table { PyramidParams table[]; };
// The upload buffer as 32-bit words (level-0 pixels are packed two per word, little-endian).
layout(std430, set = 0, binding = 2) readonly buffer Upload { uint upload_words[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Occupancy { uint occupancy[]; };

shared uint source_tile[kSourceCount];
shared uint horizontal[kSourceRows * kTileWidth];

// Reflect-101 for any index (tiny levels can need more than one reflection).
int reflect101(int i, int n) {
  if (n <= 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

// Pixel `element` of a camera's level 0 in the upload buffer: 16-bit, or 8-bit widened as Basalt
// widens 8-bit images (v << 8), which halves what crosses the bus for 8-bit cameras.
uint upload_pixel(uint camera_offset, uint element) {
  if (push.level0_from_upload == 2u) {
    const uint byte_index = 2u * camera_offset + element;
    return ((upload_words[byte_index >> 2] >> ((byte_index & 3u) * 8u)) & 0xFFu) << 8;
  }
  const uint index = camera_offset + element;
  const uint word = upload_words[index >> 1];
  return (index & 1u) != 0u ? word >> 16 : word & 0xFFFFu;
}

void main() {
  const uint local_index = gl_LocalInvocationIndex;
  const uint invocations = kTileWidth * kTileHeight;
  if (push.seed_words != 0u) {  // spread over every workgroup of the dispatch, before any early exit
    const uint group = (gl_WorkGroupID.z * gl_NumWorkGroups.y + gl_WorkGroupID.y) * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    const uint total = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z * invocations;
    for (uint i = group * invocations + local_index; i < push.seed_words; i += total) {
      occupancy[i] = upload_words[push.seed_first_word + i];
    }
  }

  const PyramidParams params = table[push.first_entry + gl_WorkGroupID.z];
  const uint tiles_x = (params.dst_width + kTileWidth - 1) / kTileWidth;
  const uint tiles_y = (params.dst_height + kTileHeight - 1) / kTileHeight;
  if (gl_WorkGroupID.x >= tiles_x || gl_WorkGroupID.y >= tiles_y) return;  // uniform: the whole tile leaves

  const int src_w = int(params.src_width);
  const int src_h = int(params.src_height);
  const int first_column = int(gl_WorkGroupID.x * kTileWidth);
  const int first_row = int(gl_WorkGroupID.y * kTileHeight);
  const int source_x0 = 2 * first_column - 2;  // unreflected source position of source_tile column 0
  const int source_y0 = 2 * first_row - 2;
  const bool from_upload = push.level0_from_upload != 0u;
  // Level-0 pixels this tile owns (only written when reading from the upload buffer).
  const int own_x_end = gl_WorkGroupID.x + 1 == tiles_x ? src_w : 2 * (first_column + int(kTileWidth));
  const int own_y_end = gl_WorkGroupID.y + 1 == tiles_y ? src_h : 2 * (first_row + int(kTileHeight));
  // All of this invocation's source loads are issued before any of them is stored: level 0 comes
  // from host memory across PCIe (microseconds a load), and a load-store loop would wait for each
  // load in turn (the compiler cannot move a load above a store to a buffer that may alias it).
  uint values[kLoadsPerInvocation];
  for (uint k = 0; k < kLoadsPerInvocation; ++k) {
    const uint i = local_index + k * invocations;
    values[k] = 0u;
    if (i >= kSourceCount) continue;
    const int sx = source_x0 + int(i % kSourceCols), sy = source_y0 + int(i / kSourceCols);
    const uint element = uint(reflect101(sy, src_h)) * params.src_width + uint(reflect101(sx, src_w));
    values[k] = from_upload ? upload_pixel(params.upload_offset, element) : uint(atlas[params.src_offset + element]);
  }
  for (uint k = 0; k < kLoadsPerInvocation; ++k) {
    const uint i = local_index + k * invocations;
    if (i >= kSourceCount) continue;
    source_tile[i] = values[k];
    if (from_upload) {
      const int sx = source_x0 + int(i % kSourceCols), sy = source_y0 + int(i / kSourceCols);
      if (sx >= 2 * first_column && sx < own_x_end && sy >= 2 * first_row && sy < own_y_end) {
        atlas[params.src_offset + uint(sy) * params.src_width + uint(sx)] = uint16_t(values[k]);  // inside: no reflection
      }
    }
  }
  barrier();

  const uint local_x = gl_LocalInvocationID.x;
  const uint local_y = gl_LocalInvocationID.y;
  for (uint r = local_y; r < kSourceRows; r += kTileHeight) {
    const uint b = r * kSourceCols + 2 * local_x;
    horizontal[r * kTileWidth + local_x] = source_tile[b] + 4 * source_tile[b + 1] + 6 * source_tile[b + 2] +
                                           4 * source_tile[b + 3] + source_tile[b + 4];
  }
  barrier();

  const uint column = uint(first_column) + local_x;
  const uint row = uint(first_row) + local_y;
  if (column >= params.dst_width || row >= params.dst_height) return;
  const uint base = 2 * local_y * kTileWidth + local_x;
  const uint sum = horizontal[base] + 4 * horizontal[base + kTileWidth] + 6 * horizontal[base + 2 * kTileWidth] +
                   4 * horizontal[base + 3 * kTileWidth] + horizontal[base + 4 * kTileWidth];
  atlas[params.dst_offset + row * params.dst_width + column] = uint16_t((sum + 128) >> 8);
}
