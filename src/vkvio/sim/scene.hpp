// SPDX-License-Identifier: BSD-3-Clause
// A scene for the simulator: an axis-aligned room seen from inside, boxes and pillars seen from
// outside, and flat parallelograms ("planes") seen from both sides, each face with a procedural
// texture at a given texel density. Read from a JSON data file (docs/simulate.md describes it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vkvio/sim/texture.hpp"

namespace vkvio::sim {

/// One textured face (a box side or a plane): how its hit points map to texels.
struct Surface {
  int texture = 0;
  float texels_per_m = 150.0f;
  float u_offset = 0.0f;  ///< texels, per-face so that equal textures do not line up
  float v_offset = 0.0f;
  float brightness = 1.0f;  ///< albedo factor
  int object = 0;           ///< index into Scene::object_names
};

struct Box {
  Eigen::Vector3f min, max;
  int first_surface = 0;  ///< six faces: -x, +x, -y, +y, -z, +z
};

struct Plane {
  Eigen::Vector3f origin, u_axis, v_axis;  ///< points origin + a·u + b·v, a, b ∈ [0, 1]
  Eigen::Vector3f normal;                  ///< unit
  Eigen::Vector3f u_dual, v_dual;          ///< a = u_dual·(p − origin), b = v_dual·(p − origin)
  int surface = 0;
};

/// What a ray hits: the distance along the unit direction, the surface and its texel coordinates.
struct RayHit {
  float t_m = 0.0f;
  int surface = -1;            ///< −1: nothing (ray leaves the room: not possible from inside)
  float u = 0.0f, v = 0.0f;    ///< level-0 texels
  float cos_incidence = 1.0f;  ///< |direction · normal|
};

struct Scene {
  std::string name;
  Box room;                ///< seen from inside; surfaces 0-5
  std::vector<Box> boxes;  ///< boxes and pillars, seen from outside
  std::vector<Plane> planes;
  std::vector<Surface> surfaces;
  std::vector<std::string> object_names;  ///< "room", then each box / pillar / plane
  std::vector<std::shared_ptr<const Texture>> textures;
  Eigen::Vector3d path_center = Eigen::Vector3d(0, 0, 1.5);  ///< where procedural trajectories go
  double path_radius_m = 1.5;

  /// Casts a ray from inside the room (`direction` unit, float for speed).
  [[nodiscard]] RayHit intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction) const;
  /// The distance from `p` to the nearest object other than the room (∞ when none) and its name;
  /// negative inside an object.
  [[nodiscard]] double clearance_m(const Eigen::Vector3d& p, std::string* nearest = nullptr) const;
  /// The distance from `p` to the nearest room wall (negative outside).
  [[nodiscard]] double room_margin_m(const Eigen::Vector3d& p) const;
};

/// Reads a scene file. Throws vkvio::Error naming the file and the key on any bad field.
Scene load_scene(const std::filesystem::path& path);

}  // namespace vkvio::sim
