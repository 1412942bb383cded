// SPDX-License-Identifier: BSD-3-Clause
// The keep-warm kernel (keep_warm.hpp): a short burst of dependent arithmetic whose only purpose is
// to keep the GPU's clock from dropping between frames. Each invocation writes its result, so that
// the work cannot be optimised away; nothing reads it.
#version 450

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint iterations; } push;
layout(std430, set = 0, binding = 0) writeonly buffer Sink { uint sink[]; };

void main() {
  uint x = gl_GlobalInvocationID.x * 2654435761u + 1u;
  for (uint i = 0; i < push.iterations; ++i) x = x * 1664525u + 1013904223u;
  sink[gl_GlobalInvocationID.x] = x;
}
