// SPDX-License-Identifier: BSD-3-Clause
// Patch KLT tracking (spec A.6–A.8): inverse-compositional SE(2) Gauss–Newton, coarse to fine,
// forward then backward, with the CPU reference's results (patch_tracker.cpp).
// One workgroup of exactly one subgroup per point: invocation `lane` owns pattern points
// lane, lane + S, …; every sum over the pattern (template mean and Jacobian sums, Hessian, target
// sums) is a partial sum per invocation combined by a subgroup reduction (KLT_USE_SUBGROUPS=1) or
// through shared memory (KLT_USE_SUBGROUPS=0, for devices without subgroup arithmetic). After each
// reduction every invocation holds the same totals, so all control flow is uniform. Used for
// temporal tracking (previous → current pyramid of one camera) and for cross-camera matching
// (camera 0 → camera c of the same frame, input = the detection slots). One dispatch runs several
// jobs (TrackParams in a job buffer, e.g. every camera's temporal tracking).
//
// A point's time is the latency of its serial chain (a GPU holds all points at once), so the
// kernel is laid out to keep that chain short rather than to save work:
// - the templates of all levels are built in one pass before any iteration (they do not depend on
//   the warp): their loads, reductions and Hessian inverses overlap, two reduction rounds per
//   direction instead of three per level;
// - every Gauss–Newton iteration needs ONE reduction round: Σ K·r over the residuals
//   r = w·n'/Σw − d is summed as n'/Σw · Σ K·w − Σ K·d, with Σw and the counts in the same round
//   (the CPU subtracts first; the difference is a rounding one, within the parity tests'
//   tolerance), and Exp(increment) needs no division (exp_terms);
// - a round reduces several independent values at once (the subgroupAdd calls pipeline; the
//   shared-memory variant needs one barrier pair per round), packed densely;
// - checks whose order cannot change the result (every failure rejects the track) are done where
//   they cost nothing: the template finiteness check rides on the iterations' rounds.
#version 450
#extension GL_EXT_shader_16bit_storage : require
#extension GL_EXT_control_flow_attributes : require
#if KLT_USE_SUBGROUPS
#extension GL_KHR_shader_subgroup_arithmetic : require
#endif
#include "pass_params.h"

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kLanes = 8;            // = subgroup size
layout(constant_id = 1) const uint kPatternPoints = 52;
layout(constant_id = 2) const uint kPointsPerLane = 7;    // ceil(kPatternPoints / kLanes)
layout(constant_id = 3) const uint kLevels = 4;           // pyramid levels (top_level < kLevels)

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

// One reduction round: the first `slots` entries of round_sums, this invocation's partial sums on
// entry, are the workgroup totals on return (the same in every invocation). Values are packed
// densely (every reduced scalar costs shuffles or shared-memory reads): the widest round, the
// Hessians, has 1.5 vec4 per level; a Gauss–Newton round has two. round_sums has a literal size
// (PyramidAtlas::kMaxLevels = 8) as glslang range-checks constant indices against a size computed
// from specialisation constants as if it were 1; entries beyond kSumSlots stay unused.
const uint kSumSlots = kLevels + (kLevels + 1u) / 2u;
vec4 round_sums[8 + 4];
#if !KLT_USE_SUBGROUPS
shared vec4 partial_sums[kSumSlots * kLanes];
#endif

void reduce_round(uint slots) {
#if KLT_USE_SUBGROUPS
  // Independent reductions issued back to back: their shuffle stages overlap.
  for (uint k = 0; k < slots; ++k) round_sums[k] = subgroupAdd(round_sums[k]);
#else
  const uint lane = gl_LocalInvocationID.x;
  for (uint k = 0; k < slots; ++k) partial_sums[k * kLanes + lane] = round_sums[k];
  barrier();
  for (uint k = 0; k < slots; ++k) {
    vec4 total = vec4(0.0);
    for (uint i = 0; i < kLanes; ++i) total += partial_sums[k * kLanes + i];
    round_sums[k] = total;
  }
  barrier();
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

// Exp(increment) needs sin θ, cos θ, sin θ / θ and (1 − cos θ) / θ, accurate to float rounding:
// Vulkan only promises 2^-11 absolute error for the built-ins, far too coarse for per-iteration
// rotations of 1e-3 rad. Below 45° they come from series, which also give both ratios without a
// division (a shorter dependency chain) and 1 − cos θ without the cancellation that keeps none of
// its digits near θ = 1e-3 (the CPU takes 2 sin²(θ/2) for that reason). Near θ = 0 the series are
// the CPU's small-angle forms to float rounding.
vec4 exp_terms(float t) {
  if (abs(t) > 0.785) {
    const float s = sin(t), c = cos(t);
    return vec4(s, c, s / t, (1.0 - c) / t);
  }
  const float t2 = t * t;
  const float s_over_t = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)));
  const float q = 1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0)));  // 2(1 − cos θ)/θ²
  return vec4(t * s_over_t, 1.0 - t2 / 2.0 * q, s_over_t, t / 2.0 * q);
}

// H⁻¹ by an LDLᵀ factorisation with diagonal pivoting, zero pivots giving zero rows (the
// behaviour of the CPU reference's Eigen LDLT solve against the identity). Every array index is a
// loop constant (the pivot swap is one predicated swap per candidate row), so that the arrays stay
// in registers: an index only known at run time puts them in scratch memory on GPUs.
mat3 ldlt_inverse(mat3 a) {
  int perm[3] = int[3](0, 1, 2);
  float m[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = a[j][i];
  }
  float d[3];
  float l[3][3] = float[3][3](float[3](1.0, 0.0, 0.0), float[3](0.0, 1.0, 0.0), float[3](0.0, 0.0, 1.0));
  for (int k = 0; k < 3; ++k) {
    int p = k;  // the first largest |diagonal| of the remaining corner
    float largest = abs(m[k][k]);
    for (int i = k + 1; i < 3; ++i) {
      if (abs(m[i][i]) > largest) {
        p = i;
        largest = abs(m[i][i]);
      }
    }
    for (int q = k + 1; q < 3; ++q) {
      if (q != p) continue;
      for (int j = 0; j < 3; ++j) {
        const float t = m[k][j]; m[k][j] = m[q][j]; m[q][j] = t;
      }
      for (int i = 0; i < 3; ++i) {
        const float t = m[i][k]; m[i][k] = m[i][q]; m[i][q] = t;
      }
      for (int j = 0; j < k; ++j) {
        const float t = l[k][j]; l[k][j] = l[q][j]; l[q][j] = t;
      }
      const int tp = perm[k]; perm[k] = perm[q]; perm[q] = tp;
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
    for (int i = 0; i < 3; ++i) {  // undo the permutation
      for (int j = 0; j < 3; ++j) {
        if (perm[i] == j) inverse[col][j] = x[i];
      }
    }
  }
  return inverse;
}

// A level as PyramidAtlas lays them out: consecutive, 64-element aligned.
Level level_at(uint base, int w0, int h0, int level) {
  uint offset = base;
  for (int l = 0; l < level; ++l) offset += (uint((w0 >> l) * (h0 >> l)) + 63u) / 64u * 64u;
  return Level(offset, w0 >> level, h0 >> level);
}

bool masked(vec2 p) {
  for (uint m = 0; m < params.tgt_num_masks; ++m) {
    const vec4 r = masks[params.tgt_mask_offset + m];
    if (p.x >= r.x && p.x < r.x + r.z && p.y >= r.y && p.y < r.y + r.w) return true;
  }
  return false;
}

bool all_finite(float v) { return !isnan(v) && !isinf(v); }

// This invocation's pattern offsets, read once at the start (before the job's parameters, so that
// the two loads overlap).
vec2 offsets[kPointsPerLane];

// The templates of one direction, per level: this invocation's mean-normalised values (−1 where
// outside the image) and solver rows K = H⁻¹·J.
float normalized[kLevels][kPointsPerLane];
vec3 solver[kLevels][kPointsPerLane];

// Builds the templates (spec A.6) of levels 0..top around ref_px (level 0) in one pass, with the
// CPU's operations per level. False when one of them is invalid (the CPU's build_patch_template
// failing on that level: the track fails whichever level fails first, so the checks may come in
// any order). `not_finite` counts this invocation's non-finite values; the caller checks its total.
bool build_templates(uint base, int w0, int h0, int top, vec2 ref_px, out float not_finite) {
  const uint lane = gl_LocalInvocationID.x;
  float value[kLevels][kPointsPerLane];
  vec3 jac[kLevels][kPointsPerLane];  // the raw Jacobian rows until the means are known
  [[unroll]] for (int level = 0; level < int(kLevels); ++level) {
    const Level ref = level_at(base, w0, h0, level);
    const vec2 center = ref_px / float(1 << level);
    vec4 sums = vec4(0.0);  // Σv, n, ΣJx, ΣJy
    float sum_j_theta = 0.0;
    for (uint m = 0; m < kPointsPerLane; ++m) {
      const uint i = lane + m * kLanes;
      value[level][m] = -1.0;
      jac[level][m] = vec3(0.0);
      if (level > top || i >= kPatternPoints) continue;
      const vec2 o = offsets[m];
      const float px = center.x + o.x, py = center.y + o.y;
      if (!in_bounds(ref, px, py)) continue;
      const vec3 vg = interpolate_with_gradient(ref, px, py);
      value[level][m] = vg.x;
      jac[level][m] = vec3(vg.y, vg.z, -o.y * vg.y + o.x * vg.z);
      sums += vec4(vg.x, 1.0, jac[level][m].x, jac[level][m].y);
      sum_j_theta += jac[level][m].z;
    }
    round_sums[level] = sums;
    if (level % 4 == 0) round_sums[int(kLevels) + level / 4] = vec4(0.0);
    round_sums[int(kLevels) + level / 4][level % 4] = sum_j_theta;
  }
  reduce_round(kLevels + (kLevels + 3u) / 4u);
  float mean[kLevels];
  vec4 hessian_sums[8 + 4];  // laid out as round_sums in the next round (this one's totals are still read)
  for (uint k = 0; k < kSumSlots; ++k) hessian_sums[k] = vec4(0.0);
  [[unroll]] for (int level = 0; level < int(kLevels); ++level) {
    mean[level] = 1.0;
    if (level > top) continue;
    const vec4 sums = round_sums[level];
    const float sum = sums.x, num_valid = sums.y;
    const vec3 sum_j_raw = vec3(sums.z, sums.w, round_sums[int(kLevels) + level / 4][level % 4]);
    if (num_valid == 0.0) return false;
    mean[level] = sum / num_valid;
    if (!(mean[level] > kEpsilon)) return false;
    const float norm = num_valid / sum;
    vec4 h0 = vec4(0.0);  // H00 H01 H02 H11
    vec2 h1 = vec2(0.0);  // H12 H22
    for (uint m = 0; m < kPointsPerLane; ++m) {
      if (value[level][m] < 0.0) continue;
      const vec3 g = norm * (jac[level][m] - (value[level][m] / sum) * sum_j_raw);
      jac[level][m] = g;
      h0 += vec4(g.x * g.x, g.x * g.y, g.x * g.z, g.y * g.y);
      h1 += vec2(g.y * g.z, g.z * g.z);
    }
    hessian_sums[level] = h0;
    hessian_sums[int(kLevels) + level / 2][2 * (level % 2)] = h1.x;
    hessian_sums[int(kLevels) + level / 2][2 * (level % 2) + 1] = h1.y;
  }
  for (uint k = 0; k < kSumSlots; ++k) round_sums[k] = hessian_sums[k];
  reduce_round(kSumSlots);
  not_finite = 0.0;
  [[unroll]] for (int level = 0; level < int(kLevels); ++level) {
    if (level > top) continue;
    const vec4 h0 = round_sums[level];
    const float h12 = round_sums[int(kLevels) + level / 2][2 * (level % 2)];
    const float h22 = round_sums[int(kLevels) + level / 2][2 * (level % 2) + 1];
    const mat3 hessian = mat3(h0.x, h0.y, h0.z, h0.y, h0.w, h12, h0.z, h12, h22);
    const mat3 hessian_inv = ldlt_inverse(hessian);
    for (uint m = 0; m < kPointsPerLane; ++m) {
      const float v = value[level][m];
      normalized[level][m] = v < 0.0 ? -1.0 : v / mean[level];
      solver[level][m] = hessian_inv * jac[level][m];
      const vec3 k = solver[level][m];
      if (!all_finite(normalized[level][m]) || !all_finite(k.x) || !all_finite(k.y) || !all_finite(k.z)) {
        not_finite += 1.0;
      }
    }
  }
  return true;
}

// One-way coarse-to-fine tracking of ref_px (level 0, in the `ref` pyramid) into `tgt`, from guess_px.
bool track_one_way(bool backward, vec2 ref_px, vec2 guess_px, out vec2 result_px) {
  const uint lane = gl_LocalInvocationID.x;
  result_px = vec2(0.0);
  const int ref_w0 = int(backward ? params.tgt_width0 : params.width0);
  const int ref_h0 = int(backward ? params.tgt_height0 : params.height0);
  const int tgt_w0 = int(backward ? params.width0 : params.tgt_width0);
  const int tgt_h0 = int(backward ? params.height0 : params.tgt_height0);
  const uint ref_base = backward ? params.tgt_offset : params.ref_offset;
  const uint tgt_base = backward ? params.ref_offset : params.tgt_offset;
  const int top = min(int(params.top_level), int(kLevels) - 1);
  float not_finite;
  if (!build_templates(ref_base, ref_w0, ref_h0, top, ref_px, not_finite)) return false;
  if (params.max_iterations == 0u) {  // no Gauss–Newton round to carry the finiteness check
    round_sums[0] = vec4(not_finite, 0.0, 0.0, 0.0);
    reduce_round(1u);
    if (round_sums[0].x != 0.0) return false;
  }
  // The Gauss–Newton round's counts travel in one float, n' + 64·(residuals + 64·non-finite
  // invocations): integers below 2^24 (n' and the residuals ≤ 52, subgroups ≤ 128 invocations), so
  // the sum is exact in any order.
  const float count_base = not_finite != 0.0 ? 4096.0 : 0.0;
  float rot_c = 1.0, rot_s = 0.0;
  vec2 t = guess_px;
  for (int level = top; level >= 0; --level) {
    const float scale = float(1 << level);
    const Level tgt = level_at(tgt_base, tgt_w0, tgt_h0, level);
    t /= scale;
    float level_normalized[kPointsPerLane];
    vec3 level_solver[kPointsPerLane];
    for (uint m = 0; m < kPointsPerLane; ++m) {
      level_normalized[m] = normalized[level][m];
      level_solver[m] = solver[level][m];
    }

    // Gauss–Newton (spec A.7 c): exactly max_iterations steps, one reduction round each.
    for (uint iteration = 0; iteration < params.max_iterations; ++iteration) {
      vec4 sum_kw = vec4(0.0);                     // Σ K·w over the residuals, Σw over the target samples
      vec4 sum_kd = vec4(0.0, 0.0, 0.0, count_base);  // Σ K·d over the residuals, the counts
      for (uint m = 0; m < kPointsPerLane; ++m) {
        const uint i = lane + m * kLanes;
        if (i >= kPatternPoints) continue;
        const vec2 o = offsets[m];
        const float qx = rot_c * o.x + (-rot_s) * o.y + t.x;
        const float qy = rot_s * o.x + rot_c * o.y + t.y;
        if (!in_bounds(tgt, qx, qy)) continue;
        const float w = interpolate(tgt, qx, qy);
        sum_kw.w += w;
        const float d = level_normalized[m];
        if (d >= 0.0) {  // a residual: template and target sample both exist
          sum_kw.xyz += level_solver[m] * w;
          sum_kd.xyz += level_solver[m] * d;
          sum_kd.w += 65.0;
        } else {
          sum_kd.w += 1.0;
        }
      }
      round_sums[0] = sum_kw;
      round_sums[1] = sum_kd;
      reduce_round(2u);
      sum_kw = round_sums[0];
      sum_kd = round_sums[1];
      const float upper = floor(sum_kd.w * (1.0 / 64.0));  // residuals + 64·non-finite
      const float num_target = sum_kd.w - 64.0 * upper;     // n'
      const float not_finite_lanes = floor(upper * (1.0 / 64.0));
      const float num_residuals = upper - 64.0 * not_finite_lanes;
      if (not_finite_lanes != 0.0) return false;
      if (!(sum_kw.w >= kEpsilon)) return false;
      if (num_residuals <= float(kPatternPoints / 2)) return false;
      const float target_norm = num_target / sum_kw.w;
      const vec3 increment = sum_kd.xyz - target_norm * sum_kw.xyz;  // −Σ K·(w·n'/Σw − d)
      if (!all_finite(increment.x) || !all_finite(increment.y) || !all_finite(increment.z) ||
          max(abs(increment.x), max(abs(increment.y), abs(increment.z))) >= kMaxIncrement) {
        return false;
      }
      // warp ← warp · Exp(increment)
      const vec4 e = exp_terms(increment.z);  // sin, cos, sin/θ, (1 − cos)/θ
      const vec2 exp_t = vec2(e.z * increment.x - e.w * increment.y, e.w * increment.x + e.z * increment.y);
      const float c = rot_c * e.y - rot_s * e.x;
      const float s = rot_s * e.y + rot_c * e.x;
      const float inv_n = inversesqrt(c * c + s * s);  // renormalised as the CPU's SE2 product
      t = vec2(rot_c * exp_t.x - rot_s * exp_t.y, rot_s * exp_t.x + rot_c * exp_t.y) + t;
      rot_c = c * inv_n;
      rot_s = s * inv_n;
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
  const uint lane = gl_LocalInvocationID.x;
  for (uint m = 0; m < kPointsPerLane; ++m) {
    const uint i = lane + m * kLanes;
    offsets[m] = i < kPatternPoints ? pattern[i] : vec2(0.0);
  }
  // The job holding this workgroup: the last one starting at or before it (a few jobs at most).
  // The job buffer is in host memory, where each dependent read is a bus round trip: the candidate
  // jobs are read whole and together (4 at a time), not their first_group first and then the job.
  params = jobs[push.first_job];
  for (uint j = 1; j < push.num_jobs; j += 4u) {
    TrackParams candidates[4];
    [[unroll]] for (uint k = 0; k < 4u; ++k) {
      if (j + k < push.num_jobs) candidates[k] = jobs[push.first_job + j + k];
    }
    [[unroll]] for (uint k = 0; k < 4u; ++k) {
      if (j + k < push.num_jobs && gl_WorkGroupID.x >= candidates[k].first_group) params = candidates[k];
    }
  }
  if (gl_WorkGroupID.x < params.first_group) return;
  const uint point = gl_WorkGroupID.x - params.first_group;
  if (point >= params.num_points) return;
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
  // Forward, then backward from the forward result: one call site, so the (long) tracking code is
  // compiled once (the trip count depends on the outcome, so compilers do not duplicate it).
  vec2 from_px = ref_px, from_guess_px = guess_px;
  for (uint direction = 0; direction < 2u && accepted; ++direction) {
    vec2 result_px = vec2(0.0);
    accepted = track_one_way(direction == 1u, from_px, from_guess_px, result_px);
    if (direction == 0u) forward_px = result_px; else backward_px = result_px;
    from_px = result_px;
    from_guess_px = result_px - (guess_px - ref_px);
  }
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
