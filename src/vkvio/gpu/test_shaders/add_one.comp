// SPDX-License-Identifier: BSD-3-Clause
// Test kernel for the gpu/ layer: data[i] += increment for i < count, workgroup width from a
// specialisation constant.
#version 450
layout(local_size_x_id = 0) in;
layout(std430, set = 0, binding = 0) buffer Data { uint data[]; };
layout(push_constant) uniform Params { uint count; uint increment; } params;
void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  data[i] += params.increment;
}
