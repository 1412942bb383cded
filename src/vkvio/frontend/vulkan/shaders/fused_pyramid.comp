// SPDX-License-Identifier: BSD-3-Clause
// Levels 1..L of every camera's pyramid in ONE dispatch, bit-exact with the CPU reference (the same
// reduction as downsample_pyramid.comp: level l+1 (c, r) = (Σ_ij w_i w_j L_l(refl(2c+i), refl(2r+j))
// + 128) >> 8, w = [1 4 6 4 1], reflect-101 borders). At small images each of the per-level
// dispatches is latency-bound (a few µs of work behind a dispatch and a barrier); here the levels
// depend on each other only inside a workgroup, through shared memory and workgroup barriers.
//
// Workgroup (i, j, camera) owns a kTileWidth × kTileHeight tile of the coarsest level L (the last
// tile of a row or column up to the level's edge) and, at every finer level l, the pixels of that
// tile scaled by 2^(L-l) (again the last tile up to the edge), so that every pixel of every level
// is written by exactly one workgroup. To make its level-L tile it needs a range of level L-1, which
// needs a larger range of level L-2, ... down to level 0: each range is the previous one's 5-tap
// footprint (2 lo - 2 .. 2 hi) clipped to the image, since reflect-101 maps the footprint back
// into it (checked below for levels of ≥ 3 pixels; smaller levels are taken whole). Neighbouring
// workgroups compute the overlaps (halos) of those ranges twice: redundant work instead of
// dependent dispatches.
//
// Shared memory: level 0's range packed two pixels a word (pairs of even index in the buffer it
// comes from, so that no pair straddles two invocations' reads). Level 1's horizontal sums, then
// level 1, are computed into registers and written over it once every invocation has read what
// it needs (barriers between). From level 1 on, `scratch` holds the range of one level (from 0,
// row stride = the range's width) and the horizontal sums of the next level's columns over it
// (from kHorizontalOffset); the vertical pass writes the next level over the previous one, which
// the horizontal pass no longer needs. Packing level 0, the largest range, is what lets 16 × 16
// tiles (level 0 read ×1.36 with its halos, against ×1.76 for 8 × 8) fit 48 KiB at 3 levels.
// Level 0 comes from the atlas or from the host-written upload buffer (8- or 16-bit pixels, as
// downsample_pyramid.comp reads it, the owned level-0 pixels then written into the atlas), and the
// dispatch copies the occupancy seeds too.
#version 450
#extension GL_EXT_shader_16bit_storage : require
#include "pyramid_common.glsl"

layout(local_size_x_id = 3) in;
layout(constant_id = 0) const uint kTileWidth = 8;   // level-L pixels a workgroup owns
layout(constant_id = 1) const uint kTileHeight = 8;
layout(constant_id = 2) const uint kLevels = 3;        // L ≥ 1 (PyramidAtlas::kMaxLevels - 1 at most)
layout(constant_id = 3) const uint kInvocations = 256;  // of the workgroup, which loops over its ranges
// The largest ranges: n at level L, 2n + 3 a level finer, so 2^k n + 3 (2^k - 1) k levels finer.
const uint kLevel0Cols = (kTileWidth << kLevels) + 3u * ((1u << kLevels) - 1u);
const uint kLevel0Rows = (kTileHeight << kLevels) + 3u * ((1u << kLevels) - 1u);
const uint kLevel1Cols = (kTileWidth << (kLevels - 1u)) + 3u * ((1u << (kLevels - 1u)) - 1u);
const uint kLevel1Rows = (kTileHeight << (kLevels - 1u)) + 3u * ((1u << (kLevels - 1u)) - 1u);
const uint kLevel2Cols = kLevels >= 2u ? (kLevel1Cols - 3u) / 2u : 0u;
const uint kPackedStride = (kLevel0Cols + 1u) / 2u + 1u;  // words of a packed level-0 row (+1: odd starts)
const uint kPackedWords = kLevel0Rows * kPackedStride;
const uint kLevel1HorizontalWords = kLevel0Rows * kLevel1Cols;
const uint kHorizontalOffset = kLevel1Cols * kLevel1Rows;  // levels ≥ 1: after the largest level-1 range
const uint kLaterWords = kHorizontalOffset + kLevel1Rows * kLevel2Cols;
// FusedPyramidShape::shared_bytes_for computes the same (4 bytes a word).
const uint kScratchWords0 = kPackedWords > kLevel1HorizontalWords ? kPackedWords : kLevel1HorizontalWords;
const uint kScratchWords = kScratchWords0 > kLaterWords ? kScratchWords0 : kLaterWords;
const uint kLevel1SumsPerInvocation = (kLevel1HorizontalWords + kInvocations - 1u) / kInvocations;
const uint kLevel1PixelsPerInvocation = (kLevel1Cols * kLevel1Rows + kInvocations - 1u) / kInvocations;
// Level 0's loads, all issued before any is used (a load-use loop would wait for each in turn, the
// more so across PCIe): at most this many 16-byte quads (16-bit pixels, the worst case) or 32-bit
// atlas pairs per invocation.
const uint kQuadsPerInvocation = (kLevel0Rows * ((kLevel0Cols + 7u) / 8u + 1u) + kInvocations - 1u) / kInvocations;
const uint kPairsPerInvocation = (kPackedWords + kInvocations - 1u) / kInvocations;
const int kMaxLevels = 8;  // PyramidAtlas::kMaxLevels

// The atlas as 32-bit words: a pair of pixels of even element index in one load.
layout(std430, set = 0, binding = 0) readonly buffer AtlasWords { uint atlas_words[]; };

shared uint scratch[kScratchWords];

// Level l's range [lo, hi) (per axis) and level l's size.
ivec2 range_lo[kMaxLevels];
ivec2 range_hi[kMaxLevels];
ivec2 level_size[kMaxLevels];

// Where level-0 pixel `e` (an index into the buffer it comes from) of range row `row` lies in the
// packed range whose row starts at buffer index `row_base` (of its column range_lo[0].x).
uint packed_word(uint row, uint row_base, uint e) { return row * kPackedStride + (e >> 1) - (row_base >> 1); }
uint packed_pixel(uint row, uint row_base, uint e) {
  return (scratch[packed_word(row, row_base, e)] >> ((e & 1u) * 16u)) & 0xFFFFu;
}
// Buffer index of level-0 pixel (range_lo[0].x, y).
uint level0_row_base(PyramidParams params, bool from_upload, int y) {
  const uint element = uint(y) * params.src_width + uint(range_lo[0].x);
  return from_upload ? upload_index(params.upload_offset, element) : params.src_offset + element;
}

// Word i of a quad by selects, not a dynamic index (which can move the array to local memory).
uint quad_word(uvec4 v, uint i) { return i == 0u ? v.x : i == 1u ? v.y : i == 2u ? v.z : v.w; }

// Level 0's range from the upload buffer into scratch (packed), one aligned 16-byte quad per
// invocation (8 16-bit or 16 8-bit pixels: fewer requests across PCIe), writing the level-0 pixels
// this workgroup owns (`own`: x0, x1, y0, y1) into the atlas.
void load_level0_from_upload(PyramidParams params, ivec4 own) {
  const ivec2 lo = range_lo[0], hi = range_hi[0];
  const uint pixels_per_quad = eight_bit_upload() ? 16u : 8u;
  const uint cols = uint(hi.x - lo.x);
  const uint quads_per_row = (cols + pixels_per_quad - 1u) / pixels_per_quad + 1u;
  const uint tasks = uint(hi.y - lo.y) * quads_per_row;
  uvec4 loaded[kQuadsPerInvocation];
  for (uint k = 0; k < kQuadsPerInvocation; ++k) {
    const uint t = gl_LocalInvocationIndex + k * kInvocations;
    const uint row_base = level0_row_base(params, true, lo.y + int(t / quads_per_row));  // index of (lo.x, y)
    const uint quad = row_base / pixels_per_quad + t % quads_per_row;
    loaded[k] = t < tasks && quad <= (row_base + cols - 1u) / pixels_per_quad ? upload_quads[quad] : uvec4(0u);
  }
  for (uint k = 0; k < kQuadsPerInvocation; ++k) {
    const uint t = gl_LocalInvocationIndex + k * kInvocations;
    const uint row = t / quads_per_row;
    const int y = lo.y + int(row);
    const uint row_base = level0_row_base(params, true, y);
    const uint quad = row_base / pixels_per_quad + t % quads_per_row;
    if (t >= tasks || quad > (row_base + cols - 1u) / pixels_per_quad) continue;
    for (uint j = 0; j < pixels_per_quad; j += 2u) {
      uint pair = 0u;
      bool any = false;
      for (uint half_index = 0; half_index < 2u; ++half_index) {
        const uint e = quad * pixels_per_quad + j + half_index;
        const int x = lo.x + int(e) - int(row_base);
        if (x < lo.x || x >= hi.x) continue;
        const uint value = unpack_pixel(quad_word(loaded[k], (j + half_index) / (pixels_per_quad / 4u)), e);
        pair |= value << (16u * half_index);
        any = true;
        if (x >= own.x && x < own.y && y >= own.z && y < own.w) {
          atlas[params.src_offset + uint(y) * params.src_width + uint(x)] = uint16_t(value);
        }
      }
      if (any) scratch[packed_word(row, row_base, quad * pixels_per_quad + j)] = pair;
    }
  }
}

// Level 0's range from the atlas into scratch (packed): one 32-bit load per pair (even element
// index, so the word is the pair; a half outside the range is never read).
void load_level0_from_atlas(PyramidParams params) {
  const ivec2 lo = range_lo[0], hi = range_hi[0];
  const uint words_per_row = (uint(hi.x - lo.x) + 1u) / 2u + 1u;
  const uint tasks = uint(hi.y - lo.y) * words_per_row;
  uint loaded[kPairsPerInvocation];
  for (uint k = 0; k < kPairsPerInvocation; ++k) {
    const uint t = gl_LocalInvocationIndex + k * kInvocations;
    const uint row_base = level0_row_base(params, false, lo.y + int(t / words_per_row));
    const uint word = (row_base >> 1) + t % words_per_row;
    loaded[k] = t < tasks && 2u * word <= row_base + uint(hi.x - lo.x) - 1u ? atlas_words[word] : 0u;
  }
  for (uint k = 0; k < kPairsPerInvocation; ++k) {
    const uint t = gl_LocalInvocationIndex + k * kInvocations;
    const uint row = t / words_per_row;
    const uint row_base = level0_row_base(params, false, lo.y + int(row));
    const uint word = (row_base >> 1) + t % words_per_row;
    if (t < tasks && 2u * word <= row_base + uint(hi.x - lo.x) - 1u) {
      scratch[packed_word(row, row_base, 2u * word)] = loaded[k];
    }
  }
}

// Level 1 from the packed level 0: horizontal sums and then level 1 itself into registers, each
// written over scratch when every invocation has read what it needs. Owned pixels into the atlas.
void reduce_level1(PyramidParams params, bool from_upload, ivec4 own) {
  const ivec2 src_lo = range_lo[0], src_n = level_size[0];
  const ivec2 dst_lo = range_lo[1];
  const uint src_rows = uint(range_hi[0].y - src_lo.y);
  const uint dst_cols = uint(range_hi[1].x - dst_lo.x), dst_rows = uint(range_hi[1].y - dst_lo.y);
  uint sums[kLevel1SumsPerInvocation];
  for (uint k = 0; k < kLevel1SumsPerInvocation; ++k) {
    const uint i = gl_LocalInvocationIndex + k * kInvocations;
    sums[k] = 0u;
    if (i >= src_rows * dst_cols) continue;
    const uint row = i / dst_cols;
    const uint row_base = level0_row_base(params, from_upload, src_lo.y + int(row));
    const uint first = row_base - uint(src_lo.x);  // buffer index of column 0 of this row
    const int x = 2 * (dst_lo.x + int(i % dst_cols));
    sums[k] = packed_pixel(row, row_base, first + uint(reflect101(x - 2, src_n.x))) +
              4u * packed_pixel(row, row_base, first + uint(reflect101(x - 1, src_n.x))) +
              6u * packed_pixel(row, row_base, first + uint(reflect101(x, src_n.x))) +
              4u * packed_pixel(row, row_base, first + uint(reflect101(x + 1, src_n.x))) +
              packed_pixel(row, row_base, first + uint(reflect101(x + 2, src_n.x)));
  }
  barrier();  // level 0 is read no more
  for (uint k = 0; k < kLevel1SumsPerInvocation; ++k) {
    const uint i = gl_LocalInvocationIndex + k * kInvocations;
    if (i < src_rows * dst_cols) scratch[i] = sums[k];
  }
  barrier();
  uint values[kLevel1PixelsPerInvocation];
  for (uint k = 0; k < kLevel1PixelsPerInvocation; ++k) {
    const uint i = gl_LocalInvocationIndex + k * kInvocations;
    values[k] = 0u;
    if (i >= dst_rows * dst_cols) continue;
    const uint column = i % dst_cols;
    const int y = 2 * (dst_lo.y + int(i / dst_cols));
    const uint sum = scratch[column + uint(reflect101(y - 2, src_n.y) - src_lo.y) * dst_cols] +
                     4u * scratch[column + uint(reflect101(y - 1, src_n.y) - src_lo.y) * dst_cols] +
                     6u * scratch[column + uint(reflect101(y, src_n.y) - src_lo.y) * dst_cols] +
                     4u * scratch[column + uint(reflect101(y + 1, src_n.y) - src_lo.y) * dst_cols] +
                     scratch[column + uint(reflect101(y + 2, src_n.y) - src_lo.y) * dst_cols];
    values[k] = (sum + 128u) >> 8;
  }
  barrier();  // the horizontal sums are read no more
  for (uint k = 0; k < kLevel1PixelsPerInvocation; ++k) {
    const uint i = gl_LocalInvocationIndex + k * kInvocations;
    if (i >= dst_rows * dst_cols) continue;
    scratch[i] = values[k];
    const int px = dst_lo.x + int(i % dst_cols), py = dst_lo.y + int(i / dst_cols);
    if (px >= own.x && px < own.y && py >= own.z && py < own.w) {
      atlas[params.dst_offset + uint(py) * params.dst_width + uint(px)] = uint16_t(values[k]);
    }
  }
  barrier();  // level 1 complete in scratch
}

// Level l ≥ 2 from level l-1 (in scratch over its range), over level l's range, into scratch; the
// pixels it owns (`own`) also into the atlas.
void reduce_level(PyramidParams params, uint l, ivec4 own) {
  const ivec2 src_lo = range_lo[l - 1], src_n = level_size[l - 1];
  const ivec2 dst_lo = range_lo[l];
  const uint src_cols = uint(range_hi[l - 1].x - src_lo.x), src_rows = uint(range_hi[l - 1].y - src_lo.y);
  const uint dst_cols = uint(range_hi[l].x - dst_lo.x), dst_rows = uint(range_hi[l].y - dst_lo.y);
  // Horizontal: every source row of the range, the destination's columns.
  for (uint i = gl_LocalInvocationIndex; i < src_rows * dst_cols; i += kInvocations) {
    const uint row = (i / dst_cols) * src_cols;
    const int x = 2 * (dst_lo.x + int(i % dst_cols));  // centre tap in level l-1
    const uint sum = scratch[row + uint(reflect101(x - 2, src_n.x) - src_lo.x)] +
                     4u * scratch[row + uint(reflect101(x - 1, src_n.x) - src_lo.x)] +
                     6u * scratch[row + uint(reflect101(x, src_n.x) - src_lo.x)] +
                     4u * scratch[row + uint(reflect101(x + 1, src_n.x) - src_lo.x)] +
                     scratch[row + uint(reflect101(x + 2, src_n.x) - src_lo.x)];
    scratch[kHorizontalOffset + i] = sum;
  }
  barrier();  // level l-1 is read no more: the vertical pass writes level l over it
  for (uint i = gl_LocalInvocationIndex; i < dst_rows * dst_cols; i += kInvocations) {
    const uint column = i % dst_cols;
    const int y = 2 * (dst_lo.y + int(i / dst_cols));
    const uint h = kHorizontalOffset + column;
    const uint sum = scratch[h + uint(reflect101(y - 2, src_n.y) - src_lo.y) * dst_cols] +
                     4u * scratch[h + uint(reflect101(y - 1, src_n.y) - src_lo.y) * dst_cols] +
                     6u * scratch[h + uint(reflect101(y, src_n.y) - src_lo.y) * dst_cols] +
                     4u * scratch[h + uint(reflect101(y + 1, src_n.y) - src_lo.y) * dst_cols] +
                     scratch[h + uint(reflect101(y + 2, src_n.y) - src_lo.y) * dst_cols];
    const uint value = (sum + 128u) >> 8;
    scratch[i] = value;
    const int px = dst_lo.x + int(column), py = dst_lo.y + int(i / dst_cols);
    if (px >= own.x && px < own.y && py >= own.z && py < own.w) {
      atlas[params.dst_offset + uint(py) * params.dst_width + uint(px)] = uint16_t(value);
    }
  }
  barrier();  // level l complete in scratch
}

void main() {
  copy_seeds(kInvocations);

  const uint camera = gl_WorkGroupID.z;
  const int levels = int(kLevels);
  // Table entry of camera `camera`, level l (its source l - 1, its destination l).
  const uint first = push.first_entry + camera;
  const PyramidParams top = table[first + uint(levels - 1) * push.level_stride];
  const uint tiles_x = (top.dst_width + kTileWidth - 1u) / kTileWidth;
  const uint tiles_y = (top.dst_height + kTileHeight - 1u) / kTileHeight;
  if (gl_WorkGroupID.x >= tiles_x || gl_WorkGroupID.y >= tiles_y) return;  // uniform: the whole tile leaves

  level_size[0] = ivec2(table[first].src_width, table[first].src_height);
  for (int l = 1; l <= levels; ++l) {
    const PyramidParams p = table[first + uint(l - 1) * push.level_stride];
    level_size[l] = ivec2(p.dst_width, p.dst_height);
  }
  const ivec2 tile = ivec2(kTileWidth, kTileHeight);
  const ivec2 origin = ivec2(gl_WorkGroupID.xy) * tile;  // at level L
  const bvec2 last = bvec2(gl_WorkGroupID.x + 1u == tiles_x, gl_WorkGroupID.y + 1u == tiles_y);
  range_lo[levels] = origin;
  range_hi[levels] = min(origin + tile, level_size[levels]);
  for (int l = levels; l >= 1; --l) {
    // The 5-tap footprint of level l's range, in level l - 1. With a level of n ≥ 3 pixels and
    // hi ≤ n / 2, reflect-101 maps it into the clipped range: -2, -1 → 2, 1 (then lo = 0 and the
    // range reaches 2 hi + 1 ≥ 3), and n → n - 2 ≥ 2 lo - 2 (as lo ≤ n / 2 - 1).
    const ivec2 n = level_size[l - 1];
    ivec2 lo = max(2 * range_lo[l] - 2, ivec2(0));
    ivec2 hi = min(2 * range_hi[l] + 1, n);
    if (n.x < 3) {
      lo.x = 0;
      hi.x = n.x;
    }
    if (n.y < 3) {
      lo.y = 0;
      hi.y = n.y;
    }
    range_lo[l - 1] = lo;
    range_hi[l - 1] = hi;
  }

  // The pixels of level l this workgroup owns: its level-L tile scaled up, the last to the edge.
  const bool from_upload = push.level0_from_upload != 0u;
  const PyramidParams level1 = table[first];
  {
    const ivec2 own_lo = origin << levels;
    const ivec2 own_hi = ivec2(last.x ? level_size[0].x : (origin.x + tile.x) << levels,
                               last.y ? level_size[0].y : (origin.y + tile.y) << levels);
    if (from_upload) {
      load_level0_from_upload(level1, ivec4(own_lo.x, own_hi.x, own_lo.y, own_hi.y));
    } else {
      load_level0_from_atlas(level1);
    }
  }
  barrier();
  for (int l = 1; l <= levels; ++l) {
    const int shift = levels - l;
    const ivec2 own_lo = origin << shift;
    const ivec2 own_hi = ivec2(last.x ? level_size[l].x : (origin.x + tile.x) << shift,
                               last.y ? level_size[l].y : (origin.y + tile.y) << shift);
    const ivec4 own = ivec4(own_lo.x, own_hi.x, own_lo.y, own_hi.y);
    if (l == 1) {
      reduce_level1(level1, from_upload, own);
    } else {
      reduce_level(table[first + uint(l - 1) * push.level_stride], uint(l), own);
    }
  }
}
