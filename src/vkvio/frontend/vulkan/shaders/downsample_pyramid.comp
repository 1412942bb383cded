// SPDX-License-Identifier: BSD-3-Clause
// One pyramid reduction step of every camera at once, bit-exact with the CPU reference:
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
#include "pyramid_common.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 0) const uint kTileWidth = 8;   // S: one subgroup per tile row
layout(constant_id = 1) const uint kTileHeight = 8;  // R
const uint kSourceRows = 2 * kTileHeight + 3;
const uint kSourceCols = 2 * kTileWidth + 3;
const uint kSourceCount = kSourceRows * kSourceCols;
const uint kLoadsPerInvocation = (kSourceCount + kTileWidth * kTileHeight - 1) / (kTileWidth * kTileHeight);
// Aligned 16-byte quads one clipped source row can touch: 8 16-bit or 16 8-bit pixels a quad.
const uint kQuadsPerRow16 = (kSourceCols + 7) / 8 + 1;
const uint kQuadsPerRow8 = (kSourceCols + 15) / 16 + 1;

shared uint source_tile[kSourceCount];
// Level 0 as read from the upload buffer: the tile's rows and columns clipped to the image.
shared uint staged[kSourceCount];
shared uint horizontal[kSourceRows * kTileWidth];

// Whether reflect101 maps every index of [first, first + count) into [lo, hi): with at most one
// reflection on either side it is monotonic there, so the two ends decide.
bool reflections_inside(int first, int count, int n, int lo, int hi) {
  const int last = first + count - 1;
  if (n <= 2 || first <= -n || last > 2 * n - 2) return false;
  const int a = reflect101(first, n), b = reflect101(last, n);
  return a >= lo && a < hi && b >= lo && b < hi;
}

// Reads the tile's source rows [y0, y1) × columns [x0, x1) of level 0 (inside the image) from the
// upload buffer into `staged`, one aligned 16-byte quad per invocation (8 16-bit or 16 8-bit
// pixels), and writes the level-0 pixels this tile owns into the atlas. Host memory is read
// across PCIe: quads issue 4× (16-bit) or 8× (8-bit) fewer read requests than one 32-bit word per
// pixel, which took up to 12 % off the stage on an H100 (the transfer itself is the rest).
void load_level0_rows(PyramidParams params, int x0, int x1, int y0, int y1, ivec4 own) {
  const uint pixels_per_quad = eight_bit_upload() ? 16u : 8u;
  const uint quads_per_row = eight_bit_upload() ? kQuadsPerRow8 : kQuadsPerRow16;
  const uint width = params.src_width;
  const uint tasks = uint(y1 - y0) * quads_per_row;
  for (uint t = gl_LocalInvocationIndex; t < tasks; t += kTileWidth * kTileHeight) {
    const uint row = uint(y0) + t / quads_per_row;
    const uint base = upload_index(params.upload_offset, row * width);  // pixel index of (0, row)
    const uint first_quad = (base + uint(x0)) / pixels_per_quad;
    const uint last_quad = (base + uint(x1) - 1u) / pixels_per_quad;
    const uint quad = first_quad + t % quads_per_row;
    if (quad > last_quad) continue;
    const uvec4 words = upload_quads[quad];
    for (uint k = 0; k < pixels_per_quad; ++k) {
      const uint index = quad * pixels_per_quad + k;
      const int x = int(index - base);
      if (x < x0 || x >= x1) continue;
      const uint value = unpack_pixel(words[k / (pixels_per_quad / 4u)], index);
      staged[(row - uint(y0)) * kSourceCols + uint(x - x0)] = value;
      if (x >= own.x && x < own.y && int(row) >= own.z && int(row) < own.w) {
        atlas[params.src_offset + row * width + uint(x)] = uint16_t(value);
      }
    }
  }
}

void main() {
  const uint local_index = gl_LocalInvocationIndex;
  const uint invocations = kTileWidth * kTileHeight;
  copy_seeds(invocations);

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
  // Level 0 from the upload buffer: quads into `staged` (the rows and columns inside the image),
  // then the tile with its reflected borders from there. Valid when every reflected position lies
  // inside the clipped range, as for all but tiny images; else the per-pixel path below.
  const int clip_x0 = max(source_x0, 0), clip_x1 = min(source_x0 + int(kSourceCols), src_w);
  const int clip_y0 = max(source_y0, 0), clip_y1 = min(source_y0 + int(kSourceRows), src_h);
  if (from_upload && reflections_inside(source_x0, int(kSourceCols), src_w, clip_x0, clip_x1) &&
      reflections_inside(source_y0, int(kSourceRows), src_h, clip_y0, clip_y1)) {
    load_level0_rows(params, clip_x0, clip_x1, clip_y0, clip_y1, ivec4(2 * first_column, own_x_end, 2 * first_row, own_y_end));
    barrier();
    for (uint i = local_index; i < kSourceCount; i += invocations) {
      const int sx = reflect101(source_x0 + int(i % kSourceCols), src_w);
      const int sy = reflect101(source_y0 + int(i / kSourceCols), src_h);
      source_tile[i] = staged[uint(sy - clip_y0) * kSourceCols + uint(sx - clip_x0)];
    }
  } else {
    // Per pixel. All of this invocation's loads are issued before any of them is stored (a
    // load-store loop would wait for each load in turn: the compiler cannot move a load above a
    // store to a buffer that may alias it).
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
