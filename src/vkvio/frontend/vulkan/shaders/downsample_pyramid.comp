// SPDX-License-Identifier: BSD-3-Clause
// One pyramid reduction step (spec A.3), bit-exact with the CPU reference: level l+1 (c, r) =
// (Σ_ij w_i w_j L_l(refl(2c+i), refl(2r+j)) + 128) >> 8, w = [1 4 6 4 1], reflect-101 borders.
// A workgroup of S × R invocations writes an S × R output tile. It first runs the horizontal pass
// over the (2R+3) source rows the tile needs (S sums per row, kept in shared memory), then each
// invocation runs the vertical pass for its pixel. Integer sums, so the pass order does not matter.
#version 450
#extension GL_EXT_shader_16bit_storage : require
#include "pass_params.h"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 0) const uint kTileWidth = 8;   // S: one subgroup per tile row
layout(constant_id = 1) const uint kTileHeight = 8;  // R
const uint kSourceRows = 2 * kTileHeight + 3;

layout(push_constant) uniform Push { PyramidParams params; };
layout(std430, set = 0, binding = 0) buffer Atlas { uint16_t atlas[]; };

shared uint horizontal[kSourceRows * kTileWidth];

// Reflect-101 for any index (tiny levels can need more than one reflection).
int reflect101(int i, int n) {
  if (n <= 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

uint source(int x, int y) {
  return uint(atlas[params.src_offset + uint(y) * params.src_width + uint(x)]);
}

void main() {
  const int local_x = int(gl_LocalInvocationID.x);
  const int local_y = int(gl_LocalInvocationID.y);
  const int column = int(gl_WorkGroupID.x * kTileWidth) + local_x;
  const int first_row = int(gl_WorkGroupID.y * kTileHeight);
  const int src_w = int(params.src_width);
  const int src_h = int(params.src_height);
  const bool column_inside = column < int(params.dst_width);

  const int cx = 2 * column;
  const int xm2 = reflect101(cx - 2, src_w), xm1 = reflect101(cx - 1, src_w), x0 = reflect101(cx, src_w);
  const int xp1 = reflect101(cx + 1, src_w), xp2 = reflect101(cx + 2, src_w);
  for (int r = local_y; r < int(kSourceRows); r += int(kTileHeight)) {
    uint sum = 0;
    if (column_inside) {
      const int y = reflect101(2 * first_row - 2 + r, src_h);
      sum = source(xm2, y) + 4 * source(xm1, y) + 6 * source(x0, y) + 4 * source(xp1, y) + source(xp2, y);
    }
    horizontal[uint(r) * kTileWidth + uint(local_x)] = sum;
  }
  barrier();

  const int row = first_row + local_y;
  if (!column_inside || row >= int(params.dst_height)) return;
  const uint base = uint(2 * local_y) * kTileWidth + uint(local_x);
  const uint sum = horizontal[base] + 4 * horizontal[base + kTileWidth] + 6 * horizontal[base + 2 * kTileWidth] +
                   4 * horizontal[base + 3 * kTileWidth] + horizontal[base + 4 * kTileWidth];
  atlas[params.dst_offset + uint(row) * params.dst_width + uint(column)] = uint16_t((sum + 128) >> 8);
}
