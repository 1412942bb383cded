// SPDX-License-Identifier: BSD-3-Clause
// Patch KLT tracking: inverse-compositional SE(2) Gauss–Newton, coarse to fine,
// forward then backward, the CPU reference's operations in the same order (patch_tracker.cpp).
// One workgroup of exactly one subgroup per point: invocation `lane` owns pattern points
// lane, lane + S, …; every sum over the pattern (template mean and Jacobian sums, Hessian, target
// mean, increment) is a partial sum per invocation combined by a subgroup reduction
// (KLT_USE_SUBGROUPS=1) or through shared memory (KLT_USE_SUBGROUPS=0, for devices without subgroup
// arithmetic). After each reduction every invocation holds the same totals, so all control flow
// is uniform. Used for temporal tracking (previous → current pyramid of one camera) and for
// cross-camera matching (camera 0 → camera c of the same frame, input = the detection slots). One
// dispatch runs several jobs (TrackParams in a job buffer, e.g. every camera's temporal tracking).
#version 450
#extension GL_EXT_shader_16bit_storage : require
#if KLT_USE_SUBGROUPS
#extension GL_KHR_shader_subgroup_arithmetic : require
#endif
#include "pass_params.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kLanes = 8;            // = subgroup size
layout(constant_id = 1) const uint kPatternPoints = 52;
layout(constant_id = 2) const uint kPointsPerLane = 7;    // ceil(kPatternPoints / kLanes)

layout(push_constant) uniform Push { TrackPush push; };
layout(std430, set = 0, binding = 0) readonly buffer Atlas { uint16_t atlas[]; };
layout(std430, set = 0, binding = 1) readonly buffer Pattern { vec2 pattern[]; };
layout(std430, set = 0, binding = 2) readonly buffer Inputs { vec4 inputs[]; };  // ref xy, guess xy
layout(std430, set = 0, binding = 3) readonly buffer Detections { uvec2 detections[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Outputs { vec4 outputs[]; };  // xy, accepted
layout(std430, set = 0, binding = 5) buffer Occupancy { uint occupancy[]; };
layout(std430, set = 0, binding = 6) readonly buffer Masks { vec4 masks[]; };  // x, y, w, h
layout(std430, set = 0, binding = 7) readonly buffer Jobs { TrackParams jobs[]; };
// Where the host reads detection slots: the matching pass, which reads cam0's slots anyway, copies
// them there, so that no copy command (and its barrier) is needed at the end of the frame.
layout(std430, set = 0, binding = 8) writeonly buffer SlotCopy { uvec2 slot_copy[]; };

TrackParams params;  // this workgroup's job

const float kEpsilon = 1.1920928955078125e-7;  // FLT_EPSILON
const float kMaxIncrement = 1e6;
const float kBorder = 2.0;
const float kSmallAngle = 3.4526698e-4;  // sqrt(FLT_EPSILON), as core/se2.hpp

#if !KLT_USE_SUBGROUPS
shared vec4 partial_sums[kLanes];
#endif

// Sum over the workgroup; every invocation gets the same total.
vec4 reduce_sum(vec4 v) {
#if KLT_USE_SUBGROUPS
  return subgroupAdd(v);
#else
  const uint lane = gl_LocalInvocationID.x;
  partial_sums[lane] = v;
  barrier();
  vec4 total = vec4(0.0);
  for (uint i = 0; i < kLanes; ++i) total += partial_sums[i];
  barrier();
  return total;
#endif
}

struct Level {
  uint offset;
  int width;
  int height;
};

bool in_bounds(Level level, float x, float y) {
  return x >= kBorder && y >= kBorder && x < float(level.width) - kBorder - 1.0 &&
         y < float(level.height) - kBorder - 1.0;
}

float pixel(Level level, int x, int y) { return float(uint(atlas[level.offset + uint(y * level.width + x)])); }

float interpolate(Level level, float x, float y) {
  const int ix = int(x), iy = int(y);
  const float dx = x - float(ix), dy = y - float(iy);
  const float ddx = 1.0 - dx, ddy = 1.0 - dy;
  return ddx * ddy * pixel(level, ix, iy) + ddx * dy * pixel(level, ix, iy + 1) + dx * ddy * pixel(level, ix + 1, iy) +
         dx * dy * pixel(level, ix + 1, iy + 1);
}

// Value and central-difference gradient of the bilinear interpolant (shared fractional weights).
vec3 interpolate_with_gradient(Level level, float x, float y) {
  const int ix = int(x), iy = int(y);
  const float dx = x - float(ix), dy = y - float(iy);
  const float ddx = 1.0 - dx, ddy = 1.0 - dy;
  const float w00 = ddx * ddy, w01 = ddx * dy, w10 = dx * ddy, w11 = dx * dy;
  float v[4][4];  // v[oy + 1][ox + 1] for the 4×4 footprint
  for (int oy = -1; oy <= 2; ++oy) {
    for (int ox = -1; ox <= 2; ++ox) v[oy + 1][ox + 1] = pixel(level, ix + ox, iy + oy);
  }
  const float at00 = w00 * v[1][1] + w01 * v[2][1] + w10 * v[1][2] + w11 * v[2][2];
  const float atp0 = w00 * v[1][2] + w01 * v[2][2] + w10 * v[1][3] + w11 * v[2][3];
  const float atm0 = w00 * v[1][0] + w01 * v[2][0] + w10 * v[1][1] + w11 * v[2][1];
  const float at0p = w00 * v[2][1] + w01 * v[3][1] + w10 * v[2][2] + w11 * v[3][2];
  const float at0m = w00 * v[0][1] + w01 * v[1][1] + w10 * v[0][2] + w11 * v[1][2];
  return vec3(at00, 0.5 * (atp0 - atm0), 0.5 * (at0p - at0m));
}

// sin and cos accurate to float rounding: Vulkan only promises 2^-11 absolute error for the
// built-ins, far too coarse for per-iteration rotations of 1e-3 rad.
vec2 sin_cos(float t) {
  if (abs(t) > 0.785) return vec2(sin(t), cos(t));
  const float t2 = t * t;
  const float s = t * (1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0))));
  const float c = 1.0 - t2 / 2.0 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0))));
  return vec2(s, c);
}

// H⁻¹ by an LDLᵀ factorisation with diagonal pivoting, zero pivots giving zero rows (the
// behaviour of the CPU reference's Eigen LDLT solve against the identity).
mat3 ldlt_inverse(mat3 a) {
  int perm[3] = int[3](0, 1, 2);
  float m[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = a[j][i];
  }
  float d[3];
  float l[3][3] = float[3][3](float[3](1.0, 0.0, 0.0), float[3](0.0, 1.0, 0.0), float[3](0.0, 0.0, 1.0));
  for (int k = 0; k < 3; ++k) {
    int p = k;
    for (int i = k + 1; i < 3; ++i) {
      if (abs(m[i][i]) > abs(m[p][p])) p = i;
    }
    if (p != k) {
      for (int j = 0; j < 3; ++j) {
        const float t = m[k][j]; m[k][j] = m[p][j]; m[p][j] = t;
      }
      for (int i = 0; i < 3; ++i) {
        const float t = m[i][k]; m[i][k] = m[i][p]; m[i][p] = t;
      }
      for (int j = 0; j < k; ++j) {
        const float t = l[k][j]; l[k][j] = l[p][j]; l[p][j] = t;
      }
      const int tp = perm[k]; perm[k] = perm[p]; perm[p] = tp;
    }
    d[k] = m[k][k];
    for (int i = k + 1; i < 3; ++i) {
      l[i][k] = abs(d[k]) > 1.175494351e-38 ? m[i][k] / d[k] : 0.0;
    }
    for (int i = k + 1; i < 3; ++i) {
      for (int j = k + 1; j < 3; ++j) m[i][j] -= l[i][k] * d[k] * l[j][k];
    }
  }
  mat3 inverse = mat3(0.0);
  for (int col = 0; col < 3; ++col) {
    float y[3];
    for (int i = 0; i < 3; ++i) {  // P b, then L y = P b
      float v = perm[i] == col ? 1.0 : 0.0;
      for (int j = 0; j < i; ++j) v -= l[i][j] * y[j];
      y[i] = v;
    }
    for (int i = 0; i < 3; ++i) y[i] = abs(d[i]) > 1.175494351e-38 ? y[i] / d[i] : 0.0;
    float x[3];
    for (int i = 2; i >= 0; --i) {  // Lᵀ x = y
      float v = y[i];
      for (int j = i + 1; j < 3; ++j) v -= l[j][i] * x[j];
      x[i] = v;
    }
    for (int i = 0; i < 3; ++i) inverse[col][perm[i]] = x[i];  // undo the permutation
  }
  return inverse;
}

// Level offsets as PyramidAtlas lays them out: consecutive, 64-element aligned.
uint level_offset(uint base, int w0, int h0, int level) {
  uint offset = base;
  for (int l = 0; l < level; ++l) offset += (uint((w0 >> l) * (h0 >> l)) + 63u) / 64u * 64u;
  return offset;
}

bool masked(vec2 p) {
  for (uint m = 0; m < params.tgt_num_masks; ++m) {
    const vec4 r = masks[params.tgt_mask_offset + m];
    if (p.x >= r.x && p.x < r.x + r.z && p.y >= r.y && p.y < r.y + r.w) return true;
  }
  return false;
}

bool all_finite(float v) { return !isnan(v) && !isinf(v); }

// One-way coarse-to-fine tracking of ref_px (level 0, in the `ref` pyramid) into `tgt`, from guess_px.
bool track_one_way(bool backward, vec2 ref_px, vec2 guess_px, out vec2 result_px) {
  const uint lane = gl_LocalInvocationID.x;
  const int ref_w0 = int(backward ? params.tgt_width0 : params.width0);
  const int ref_h0 = int(backward ? params.tgt_height0 : params.height0);
  const int tgt_w0 = int(backward ? params.width0 : params.tgt_width0);
  const int tgt_h0 = int(backward ? params.height0 : params.tgt_height0);
  // This invocation's pattern offsets, read once here instead of at every level and iteration.
  vec2 offsets[kPointsPerLane];
  for (uint m = 0; m < kPointsPerLane; ++m) {
    const uint i = lane + m * kLanes;
    offsets[m] = i < kPatternPoints ? pattern[i] : vec2(0.0);
  }
  float rot_c = 1.0, rot_s = 0.0;
  vec2 t = guess_px;
  for (int level = int(params.top_level); level >= 0; --level) {
    const float scale = float(1 << level);
    const uint ref_base = backward ? params.tgt_offset : params.ref_offset;
    const uint tgt_base = backward ? params.ref_offset : params.tgt_offset;
    const Level ref = Level(level_offset(ref_base, ref_w0, ref_h0, level), ref_w0 >> level, ref_h0 >> level);
    const Level tgt = Level(level_offset(tgt_base, tgt_w0, tgt_h0, level), tgt_w0 >> level, tgt_h0 >> level);
    t /= scale;
    const vec2 center = ref_px / scale;

    // Template: values, raw Jacobian rows, their sums.
    float value[kPointsPerLane];
    vec3 j_raw[kPointsPerLane];
    vec4 sums = vec4(0.0);  // Σv, n, ΣJx, ΣJy
    float sum_j_theta = 0.0;
    for (uint m = 0; m < kPointsPerLane; ++m) {
      const uint i = lane + m * kLanes;
      value[m] = -1.0;
      j_raw[m] = vec3(0.0);
      if (i >= kPatternPoints) continue;
      const vec2 o = offsets[m];
      const float px = center.x + o.x, py = center.y + o.y;
      if (!in_bounds(ref, px, py)) continue;
      const vec3 vg = interpolate_with_gradient(ref, px, py);
      value[m] = vg.x;
      j_raw[m] = vec3(vg.y, vg.z, -o.y * vg.y + o.x * vg.z);
      sums += vec4(vg.x, 1.0, j_raw[m].x, j_raw[m].y);
      sum_j_theta += j_raw[m].z;
    }
    sums = reduce_sum(sums);
    sum_j_theta = reduce_sum(vec4(sum_j_theta, 0.0, 0.0, 0.0)).x;
    const float sum = sums.x, num_valid = sums.y;
    const vec3 sum_j_raw = vec3(sums.z, sums.w, sum_j_theta);
    if (num_valid == 0.0) return false;
    const float mean = sum / num_valid;
    if (!(mean > kEpsilon)) return false;
    const float norm = num_valid / sum;
    vec3 jac[kPointsPerLane];
    vec4 h0 = vec4(0.0), h1 = vec4(0.0);  // H00 H01 H02 H11, H12 H22
    for (uint m = 0; m < kPointsPerLane; ++m) {
      jac[m] = vec3(0.0);
      if (value[m] < 0.0) continue;
      jac[m] = norm * (j_raw[m] - (value[m] / sum) * sum_j_raw);
      const vec3 g = jac[m];
      h0 += vec4(g.x * g.x, g.x * g.y, g.x * g.z, g.y * g.y);
      h1 += vec4(g.y * g.z, g.z * g.z, 0.0, 0.0);
    }
    h0 = reduce_sum(h0);
    h1 = reduce_sum(h1);
    const mat3 hessian = mat3(h0.x, h0.y, h0.z, h0.y, h0.w, h1.x, h0.z, h1.x, h1.y);
    const mat3 hessian_inv = ldlt_inverse(hessian);
    float normalized[kPointsPerLane];
    vec3 solver[kPointsPerLane];
    float not_finite = 0.0;
    for (uint m = 0; m < kPointsPerLane; ++m) {
      normalized[m] = value[m] < 0.0 ? -1.0 : value[m] / mean;
      solver[m] = hessian_inv * jac[m];
      if (!all_finite(normalized[m]) || !all_finite(solver[m].x) || !all_finite(solver[m].y) || !all_finite(solver[m].z)) {
        not_finite += 1.0;
      }
    }
    if (reduce_sum(vec4(not_finite, 0.0, 0.0, 0.0)).x != 0.0) return false;

    // Gauss–Newton: exactly max_iterations steps.
    for (uint iteration = 0; iteration < params.max_iterations; ++iteration) {
      float samples[kPointsPerLane];
      vec4 target_sums = vec4(0.0);  // Σw, n'
      for (uint m = 0; m < kPointsPerLane; ++m) {
        const uint i = lane + m * kLanes;
        samples[m] = -1.0;
        if (i >= kPatternPoints) continue;
        const vec2 o = offsets[m];
        const float qx = rot_c * o.x + (-rot_s) * o.y + t.x;
        const float qy = rot_s * o.x + rot_c * o.y + t.y;
        if (!in_bounds(tgt, qx, qy)) continue;
        samples[m] = interpolate(tgt, qx, qy);
        target_sums += vec4(samples[m], 1.0, 0.0, 0.0);
      }
      target_sums = reduce_sum(target_sums);
      if (!(target_sums.x >= kEpsilon)) return false;
      const float target_norm = target_sums.y / target_sums.x;
      vec4 step = vec4(0.0);  // K r, number of residuals
      for (uint m = 0; m < kPointsPerLane; ++m) {
        if (samples[m] >= 0.0 && normalized[m] >= 0.0) {
          const float r = samples[m] * target_norm - normalized[m];
          step += vec4(solver[m] * r, 1.0);
        }
      }
      step = reduce_sum(step);
      if (step.w <= float(kPatternPoints / 2)) return false;
      const vec3 increment = -step.xyz;
      if (!all_finite(increment.x) || !all_finite(increment.y) || !all_finite(increment.z) ||
          max(abs(increment.x), max(abs(increment.y), abs(increment.z))) >= kMaxIncrement) {
        return false;
      }
      // warp ← warp · Exp(increment)
      const float theta = increment.z;
      const vec2 sc = sin_cos(theta);
      float s_over_t, one_minus_c_over_t;
      if (abs(theta) < kSmallAngle) {
        const float t2 = theta * theta;
        s_over_t = 1.0 - t2 / 6.0;
        one_minus_c_over_t = theta / 2.0 - theta * t2 / 24.0;
      } else {
        s_over_t = sc.x / theta;
        one_minus_c_over_t = (1.0 - sc.y) / theta;
      }
      const vec2 exp_t = vec2(s_over_t * increment.x - one_minus_c_over_t * increment.y,
                              one_minus_c_over_t * increment.x + s_over_t * increment.y);
      const float c = rot_c * sc.y - rot_s * sc.x;
      const float s = rot_s * sc.y + rot_c * sc.x;
      const float n = sqrt(c * c + s * s);
      t = vec2(rot_c * exp_t.x - rot_s * exp_t.y, rot_s * exp_t.x + rot_c * exp_t.y) + t;
      rot_c = c / n;
      rot_s = s / n;
      if (!in_bounds(tgt, t.x, t.y)) return false;
    }
    t *= scale;
  }
  result_px = t;
  return true;
}

// Exact floor((p − start) / C) by comparisons (GPU division is not correctly rounded).
int grid_index(float p, uint start, uint cell_px) {
  const float rel = p - float(start);
  int i = int(rel / float(cell_px));
  while (i > 0 && rel < float(uint(i) * cell_px)) --i;
  while (rel >= float(uint(i + 1) * cell_px)) ++i;
  return i;
}

void main() {
  // The job holding this workgroup: the last one starting at or before it (a few jobs at most).
  uint job = push.first_job;
  for (uint j = 1; j < push.num_jobs; ++j) {
    if (gl_WorkGroupID.x >= jobs[push.first_job + j].first_group) job = push.first_job + j;
  }
  params = jobs[job];
  if (gl_WorkGroupID.x < params.first_group) return;
  const uint point = gl_WorkGroupID.x - params.first_group;
  if (point >= params.num_points) return;
  const uint lane = gl_LocalInvocationID.x;
  vec2 ref_px, guess_px;
  if (params.input_mode == 1) {
    const uvec2 slot = detections[params.input_offset + point];
    if (params.copy_slots != 0 && lane == 0) slot_copy[params.input_offset + point] = slot;
    if (slot.y == 0) {  // empty detection slot
      if (lane == 0) outputs[params.output_offset + point] = vec4(0.0);
      return;
    }
    ref_px = vec2(float(slot.x & 0xFFFFu), float(slot.x >> 16));
    guess_px = ref_px;
  } else {
    const vec4 input_point = inputs[params.input_offset + point];
    ref_px = input_point.xy;
    guess_px = input_point.zw;
  }

  vec2 forward_px = vec2(0.0), backward_px = vec2(0.0);
  bool accepted = guess_px.x >= 0.0 && guess_px.y >= 0.0 && guess_px.x < float(params.tgt_width0) &&
                  guess_px.y < float(params.tgt_height0);
  if (accepted && params.input_mode == 1) accepted = !masked(guess_px);  // the host pre-checks list inputs
  if (accepted) accepted = track_one_way(false, ref_px, guess_px, forward_px);
  if (accepted) accepted = track_one_way(true, forward_px, forward_px - (guess_px - ref_px), backward_px);
  if (accepted) {
    const vec2 d = ref_px - backward_px;
    accepted = d.x * d.x + d.y * d.y < params.max_recovered_dist2 && !masked(forward_px);
  }
  if (lane != 0) return;
  outputs[params.output_offset + point] = vec4(forward_px, accepted ? 1.0 : 0.0, 0.0);
  if (accepted && params.mark_occupancy != 0 && forward_px.x >= float(params.grid_x_start) &&
      forward_px.y >= float(params.grid_y_start)) {
    const int col = grid_index(forward_px.x, params.grid_x_start, params.grid_cell_px);
    const int row = grid_index(forward_px.y, params.grid_y_start, params.grid_cell_px);
    if (col < int(params.grid_cols) && row < int(params.grid_rows)) {
      atomicOr(occupancy[params.occupancy_offset + uint(col) * params.grid_rows + uint(row)], 1u);
    }
  }
}
