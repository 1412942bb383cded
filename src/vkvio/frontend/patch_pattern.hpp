// SPDX-License-Identifier: BSD-3-Clause
// Basalt's KLT sample patterns, the single source for the CPU tracker and for the table the
// Vulkan frontend uploads. Offsets are in pixels of the pyramid level being tracked, x right, y
// down, in storage order: the order fixes the float summation order, so both frontends must
// iterate the points in this order.
#pragma once

#include <array>
#include <cstddef>

namespace vkvio::frontend {

struct PatternPoint {
  float x;
  float y;
};

inline constexpr std::size_t kMaxPatternPoints = 52;

/// A pattern: its Basalt id (24, 50, 51, 52), the number of points used and the offsets.
struct PatchPattern {
  int id = 0;
  int num_points = 0;
  std::array<PatternPoint, kMaxPatternPoints> offsets_px{};
};

namespace detail {

/// Pattern52: the odd lattice points of [−7, 7]² with x² + y² ≤ 58, rows from y = 7 down to
/// y = −7, x increasing within a row (Basalt's table).
inline constexpr std::array<PatternPoint, 52> kPattern52 = {{
    {-3, 7},  {-1, 7},  {1, 7},   {3, 7},                                        // y = 7
    {-5, 5},  {-3, 5},  {-1, 5},  {1, 5},   {3, 5},  {5, 5},                     // y = 5
    {-7, 3},  {-5, 3},  {-3, 3},  {-1, 3},  {1, 3},  {3, 3},  {5, 3},  {7, 3},   // y = 3
    {-7, 1},  {-5, 1},  {-3, 1},  {-1, 1},  {1, 1},  {3, 1},  {5, 1},  {7, 1},   // y = 1
    {-7, -1}, {-5, -1}, {-3, -1}, {-1, -1}, {1, -1}, {3, -1}, {5, -1}, {7, -1},  // y = −1
    {-7, -3}, {-5, -3}, {-3, -3}, {-1, -3}, {1, -3}, {3, -3}, {5, -3}, {7, -3},  // y = −3
    {-5, -5}, {-3, -5}, {-1, -5}, {1, -5},  {3, -5}, {5, -5},                    // y = −5
    {-3, -7}, {-1, -7}, {1, -7},  {3, -7},                                       // y = −7
}};

/// Pattern24: the odd lattice diamond, rows y = 5 … −5.
inline constexpr std::array<PatternPoint, 24> kPattern24 = {{
    {-1, 5},  {1, 5},                                         //
    {-3, 3},  {-1, 3},  {1, 3},   {3, 3},                     //
    {-5, 1},  {-3, 1},  {-1, 1},  {1, 1},  {3, 1},  {5, 1},   //
    {-5, -1}, {-3, -1}, {-1, -1}, {1, -1}, {3, -1}, {5, -1},  //
    {-3, -3}, {-1, -3}, {1, -3},  {3, -3},                    //
    {-1, -5}, {1, -5},                                        //
}};

template <std::size_t N>
constexpr PatchPattern make_pattern(int id, const std::array<PatternPoint, N>& base, float scale) {
  PatchPattern pattern;
  pattern.id = id;
  pattern.num_points = static_cast<int>(N);
  for (std::size_t i = 0; i < N; ++i) pattern.offsets_px[i] = {base[i].x * scale, base[i].y * scale};
  return pattern;
}

}  // namespace detail

/// Pattern51 ("51" is a name, not a count: 52 points) is Pattern52 at half scale; every shipped
/// Basalt config uses it. Pattern50 is Pattern52 at 0.75.
inline constexpr PatchPattern kPattern24 = detail::make_pattern(24, detail::kPattern24, 1.0f);
inline constexpr PatchPattern kPattern50 = detail::make_pattern(50, detail::kPattern52, 0.75f);
inline constexpr PatchPattern kPattern51 = detail::make_pattern(51, detail::kPattern52, 0.5f);
inline constexpr PatchPattern kPattern52 = detail::make_pattern(52, detail::kPattern52, 1.0f);

/// The pattern with Basalt id `id` (24, 50, 51 or 52), nullptr for any other id.
constexpr const PatchPattern* find_patch_pattern(int id) {
  switch (id) {
    case 24: return &kPattern24;
    case 50: return &kPattern50;
    case 51: return &kPattern51;
    case 52: return &kPattern52;
    default: return nullptr;
  }
}

}  // namespace vkvio::frontend
