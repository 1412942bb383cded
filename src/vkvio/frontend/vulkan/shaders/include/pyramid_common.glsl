// SPDX-License-Identifier: BSD-3-Clause
// What both pyramid shaders (downsample_pyramid.comp: one level a dispatch; fused_pyramid.comp: every
// level in one) share: the bindings of PyramidPass's descriptor set, the push constants, the
// reflect-101 border rule and the reading of level 0 from the host-written upload buffer. Include it
// after `#extension GL_EXT_shader_16bit_storage : require` (GLSL, hence not .h: no clang-format).
#ifndef VKVIO_PYRAMID_COMMON_H
#define VKVIO_PYRAMID_COMMON_H

#include "pass_params.h"

layout(push_constant) uniform Push { PyramidPush push; };
layout(std430, set = 0, binding = 0) buffer Atlas { uint16_t atlas[]; };
layout(std430, set = 0, binding = 1) readonly buffer Table { PyramidParams table[]; };
// The upload buffer as 32-bit words (level-0 pixels are packed two per word, little-endian).
layout(std430, set = 0, binding = 2) readonly buffer Upload { uint upload_words[]; };
// The same buffer as 16-byte quads: level 0 is read a quad per invocation (fewer PCIe requests).
layout(std430, set = 0, binding = 2) readonly buffer UploadQuads { uvec4 upload_quads[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Occupancy { uint occupancy[]; };

// Reflect-101 for any index (tiny levels can need more than one reflection).
int reflect101(int i, int n) {
  if (uint(i) < uint(n)) return i;  // the common case, inside
  if (n <= 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

// The upload buffer holds 16-bit pixels, or 8-bit ones widened here as Basalt widens 8-bit images
// (v << 8), which halves what crosses the bus for 8-bit cameras. Pixel indices below count pixels
// of the upload's format from the buffer's start.
bool eight_bit_upload() { return push.level0_from_upload == 2u; }

// Pixel `index` out of the 32-bit word holding it (little-endian packing).
uint unpack_pixel(uint word, uint index) {
  return eight_bit_upload() ? ((word >> ((index & 3u) * 8u)) & 0xFFu) << 8 : (index & 1u) != 0u ? word >> 16 : word & 0xFFFFu;
}

// Pixel index of `element` of the camera whose level 0 starts at 16-bit element `camera_offset`
// (an 8-bit image starts at the same byte).
uint upload_index(uint camera_offset, uint element) {
  return (eight_bit_upload() ? 2u * camera_offset : camera_offset) + element;
}

uint upload_pixel(uint camera_offset, uint element) {
  const uint index = upload_index(camera_offset, element);
  return unpack_pixel(upload_words[index >> (eight_bit_upload() ? 2u : 1u)], index);
}

// The frame's occupancy seeds, upload → occupancy buffer, spread over every workgroup of the
// dispatch (call before any early exit).
void copy_seeds(uint invocations) {
  if (push.seed_words == 0u) return;
  const uint group = (gl_WorkGroupID.z * gl_NumWorkGroups.y + gl_WorkGroupID.y) * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  const uint total = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z * invocations;
  for (uint i = group * invocations + gl_LocalInvocationIndex; i < push.seed_words; i += total) {
    occupancy[i] = upload_words[push.seed_first_word + i];
  }
}

#endif
