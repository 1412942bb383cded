// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/scene.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "vkvio/core/error.hpp"
#include "vkvio/sim/random.hpp"

namespace vkvio::sim {
namespace {

using nlohmann::json;

struct SceneFile {
  std::string path;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw make_error("{}: \"{}\": {}", path, key, what);
  }
  Eigen::Vector3f vec3(const json& j, const std::string& key) const {
    if (!j.is_array() || j.size() != 3) fail(key, "expected [x, y, z] in metres");
    Eigen::Vector3f v;
    for (int i = 0; i < 3; ++i) {
      if (!j[static_cast<std::size_t>(i)].is_number()) fail(key, "expected numbers");
      v[i] = j[static_cast<std::size_t>(i)].get<float>();
    }
    return v;
  }
  double number(const json& obj, const std::string& key, const std::string& where, double fallback) const {
    if (!obj.contains(key)) return fallback;
    if (!obj[key].is_number()) fail(where + "." + key, "expected a number");
    return obj[key].get<double>();
  }
};

TextureSpec texture_spec(const SceneFile& file, const json& j, const std::string& where, uint64_t index) {
  TextureSpec spec;
  spec.seed = index + 1;
  if (!j.is_object()) file.fail(where, "expected an object {\"type\": \"mix\" | \"checker\" | \"constant\", ...}");
  const std::string type = j.value("type", std::string("mix"));
  if (type == "mix") {
    spec.kind = TextureKind::Mix;
  } else if (type == "checker") {
    spec.kind = TextureKind::Checker;
  } else if (type == "constant") {
    spec.kind = TextureKind::Constant;
  } else {
    file.fail(where + ".type", "unknown texture type '" + type + "' (mix, checker, constant)");
  }
  spec.size_texels = static_cast<int>(file.number(j, "size", where, spec.kind == TextureKind::Mix ? 1024 : 256));
  spec.seed = static_cast<uint64_t>(file.number(j, "seed", where, static_cast<double>(spec.seed)));
  spec.square_texels = static_cast<int>(file.number(j, "square_texels", where, 32));
  spec.shapes = static_cast<int>(file.number(j, "shapes", where, spec.size_texels * spec.size_texels / 600));
  spec.value = static_cast<float>(file.number(j, "value", where, 128));
  return spec;
}

/// "texture" and "texels_per_m" of a box (one value or six, face order -x +x -y +y -z +z).
void add_faces(const SceneFile& file, const json& obj, const std::string& where, int object, std::size_t num_textures,
               Scene& scene, int faces) {
  for (int f = 0; f < faces; ++f) {
    Surface s;
    s.object = object;
    auto pick = [&](const char* key, double fallback) {
      if (!obj.contains(key)) return fallback;
      const json& v = obj[key];
      if (v.is_number()) return v.get<double>();
      if (v.is_array() && static_cast<int>(v.size()) == faces && v[static_cast<std::size_t>(f)].is_number()) {
        return v[static_cast<std::size_t>(f)].get<double>();
      }
      file.fail(where + "." + key, fmt::format("expected a number or an array of {} numbers", faces));
    };
    s.texture = static_cast<int>(pick("texture", object % static_cast<int>(std::max<std::size_t>(1, num_textures))));
    if (s.texture < 0 || static_cast<std::size_t>(s.texture) >= num_textures) {
      file.fail(where + ".texture", fmt::format("{} is not a texture index (0..{})", s.texture, num_textures - 1));
    }
    s.texels_per_m = static_cast<float>(pick("texels_per_m", 150.0));
    if (!(s.texels_per_m > 0.0f)) file.fail(where + ".texels_per_m", "must be > 0");
    // Per-face offset and brightness from the face's index: fixed by the scene file alone.
    const uint64_t h = hash_combine(0x5CE7E, scene.surfaces.size());
    s.u_offset = static_cast<float>(to_unit(h) * 4096.0);
    s.v_offset = static_cast<float>(to_unit(mix64(h)) * 4096.0);
    s.brightness = static_cast<float>(obj.contains("brightness") ? file.number(obj, "brightness", where, 1.0)
                                                                 : 0.8 + 0.25 * to_unit(mix64(h + 1)));
    scene.surfaces.push_back(s);
  }
}

Box read_box(const SceneFile& file, const json& obj, const std::string& where) {
  if (!obj.contains("min") || !obj.contains("max")) file.fail(where, "needs \"min\" and \"max\"");
  Box b;
  b.min = file.vec3(obj["min"], where + ".min");
  b.max = file.vec3(obj["max"], where + ".max");
  if (!(b.min.array() < b.max.array()).all()) file.fail(where, "\"min\" must be below \"max\" on every axis");
  return b;
}

/// Slab test of a ray against a box: entry distance and the axis it enters through.
inline bool slab_entry(const Box& b, const Eigen::Vector3f& o, const Eigen::Vector3f& inv_d, float& t_near, int& axis) {
  float t0 = -std::numeric_limits<float>::infinity(), t1 = std::numeric_limits<float>::infinity();
  axis = 0;
  for (int a = 0; a < 3; ++a) {
    float lo = (b.min[a] - o[a]) * inv_d[a], hi = (b.max[a] - o[a]) * inv_d[a];
    if (lo > hi) std::swap(lo, hi);
    if (lo > t0) {
      t0 = lo;
      axis = a;
    }
    t1 = std::min(t1, hi);
  }
  t_near = t0;
  return t0 <= t1 && t0 > 0.0f;
}

/// The two in-face axes of a face whose normal is along `axis`.
inline void face_axes(int axis, int& a, int& b) {
  a = axis == 0 ? 1 : 0;
  b = axis == 2 ? 1 : 2;
}

}  // namespace

RayHit Scene::intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const {
  const Eigen::Vector3f inv_d = d.cwiseInverse();
  RayHit hit;
  // Room exit: the nearest far slab.
  float t_exit = std::numeric_limits<float>::infinity();
  int exit_axis = 0;
  for (int a = 0; a < 3; ++a) {
    const float t = ((inv_d[a] > 0.0f ? room.max[a] : room.min[a]) - o[a]) * inv_d[a];
    if (t < t_exit) {
      t_exit = t;
      exit_axis = a;
    }
  }
  hit.t_m = t_exit;
  hit.surface = 2 * exit_axis + (d[exit_axis] > 0.0f ? 1 : 0);
  int hit_axis = exit_axis;
  for (const Box& b : boxes) {
    float t;
    int axis;
    if (slab_entry(b, o, inv_d, t, axis) && t < hit.t_m) {
      hit.t_m = t;
      hit_axis = axis;
      hit.surface = b.first_surface + 2 * axis + (d[axis] > 0.0f ? 0 : 1);
    }
  }
  const Eigen::Vector3f p_box = o + hit.t_m * d;
  bool on_plane = false;
  for (const Plane& pl : planes) {
    const float dn = pl.normal.dot(d);
    if (std::abs(dn) < 1e-9f) continue;
    const float t = pl.normal.dot(pl.origin - o) / dn;
    if (!(t > 0.0f) || t >= hit.t_m) continue;
    const Eigen::Vector3f rel = o + t * d - pl.origin;
    const float a = pl.u_dual.dot(rel), b = pl.v_dual.dot(rel);
    if (a < 0.0f || a > 1.0f || b < 0.0f || b > 1.0f) continue;
    const Surface& s = surfaces[static_cast<std::size_t>(pl.surface)];
    hit.t_m = t;
    hit.surface = pl.surface;
    hit.u = a * pl.u_axis.norm() * s.texels_per_m + s.u_offset;
    hit.v = b * pl.v_axis.norm() * s.texels_per_m + s.v_offset;
    hit.cos_incidence = std::abs(dn);
    on_plane = true;
  }
  if (!on_plane) {
    const Surface& s = surfaces[static_cast<std::size_t>(hit.surface)];
    int a, b;
    face_axes(hit_axis, a, b);
    hit.u = p_box[a] * s.texels_per_m + s.u_offset;
    hit.v = p_box[b] * s.texels_per_m + s.v_offset;
    hit.cos_incidence = std::abs(d[hit_axis]);
  }
  return hit;
}

double Scene::clearance_m(const Eigen::Vector3d& p, std::string* nearest) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Eigen::Vector3d lo = boxes[i].min.cast<double>(), hi = boxes[i].max.cast<double>();
    const Eigen::Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    double dist = outside.norm();
    if (dist == 0.0) dist = -(p - lo).cwiseMin(hi - p).minCoeff();
    if (dist < best) {
      best = dist;
      if (nearest != nullptr)
        *nearest =
            object_names[static_cast<std::size_t>(surfaces[static_cast<std::size_t>(boxes[i].first_surface)].object)];
    }
  }
  for (const Plane& pl : planes) {
    const Eigen::Vector3d rel = p - pl.origin.cast<double>();
    const double a = std::clamp(static_cast<double>(pl.u_dual.cast<double>().dot(rel)), 0.0, 1.0);
    const double b = std::clamp(static_cast<double>(pl.v_dual.cast<double>().dot(rel)), 0.0, 1.0);
    const Eigen::Vector3d q = pl.origin.cast<double>() + a * pl.u_axis.cast<double>() + b * pl.v_axis.cast<double>();
    const double dist = (p - q).norm();
    if (dist < best) {
      best = dist;
      if (nearest != nullptr)
        *nearest = object_names[static_cast<std::size_t>(surfaces[static_cast<std::size_t>(pl.surface)].object)];
    }
  }
  return best;
}

double Scene::room_margin_m(const Eigen::Vector3d& p) const {
  return (p - room.min.cast<double>()).cwiseMin(room.max.cast<double>() - p).minCoeff();
}

Scene load_scene(const std::filesystem::path& path) {
  const SceneFile file{path.string()};
  std::ifstream in(path);
  if (!in) throw make_error("{}: cannot open the scene file", path.string());
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw make_error("{}: not valid JSON: {}", path.string(), e.what());
  }
  if (!j.is_object()) throw make_error("{}: expected a JSON object", path.string());
  Scene scene;
  scene.name = j.value("name", path.stem().string());

  std::vector<TextureSpec> specs;
  if (j.contains("textures")) {
    if (!j["textures"].is_array() || j["textures"].empty()) file.fail("textures", "expected a non-empty array");
    for (std::size_t i = 0; i < j["textures"].size(); ++i) {
      specs.push_back(texture_spec(file, j["textures"][i], fmt::format("textures[{}]", i), i));
    }
  } else {
    for (uint64_t i = 0; i < 8; ++i) specs.push_back(texture_spec(file, json::object(), "textures", i));
  }
  scene.textures.resize(specs.size());
  tbb::parallel_for(std::size_t{0}, specs.size(),
                    [&](std::size_t i) { scene.textures[i] = std::make_shared<const Texture>(specs[i]); });

  if (!j.contains("room")) file.fail("room", "missing (the room's \"min\" and \"max\")");
  scene.room = read_box(file, j["room"], "room");
  scene.object_names.push_back("room");
  add_faces(file, j["room"], "room", 0, specs.size(), scene, 6);

  auto array_of = [&](const char* key) {
    if (!j.contains(key)) return json::array();
    if (!j[key].is_array()) file.fail(key, "expected an array");
    return j[key];
  };
  const json boxes = array_of("boxes");
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string where = fmt::format("boxes[{}]", i);
    Box b = read_box(file, boxes[i], where);
    b.first_surface = static_cast<int>(scene.surfaces.size());
    scene.object_names.push_back(boxes[i].value("name", where));
    add_faces(file, boxes[i], where, static_cast<int>(scene.object_names.size() - 1), specs.size(), scene, 6);
    scene.boxes.push_back(b);
  }
  const json pillars = array_of("pillars");
  for (std::size_t i = 0; i < pillars.size(); ++i) {
    const std::string where = fmt::format("pillars[{}]", i);
    const json& p = pillars[i];
    if (!p.contains("center") || !p["center"].is_array() || p["center"].size() != 2 || !p.contains("size") ||
        !p["size"].is_array() || p["size"].size() != 2) {
      file.fail(where, "needs \"center\": [x, y] and \"size\": [sx, sy] in metres");
    }
    Box b;
    const float cx = p["center"][0].get<float>(), cy = p["center"][1].get<float>();
    const float sx = p["size"][0].get<float>(), sy = p["size"][1].get<float>();
    if (!(sx > 0 && sy > 0)) file.fail(where + ".size", "must be > 0");
    // A pillar stands from the floor to the ceiling.
    b.min = Eigen::Vector3f(cx - sx / 2, cy - sy / 2, scene.room.min.z());
    b.max = Eigen::Vector3f(cx + sx / 2, cy + sy / 2, scene.room.max.z());
    b.first_surface = static_cast<int>(scene.surfaces.size());
    scene.object_names.push_back(p.value("name", where));
    add_faces(file, p, where, static_cast<int>(scene.object_names.size() - 1), specs.size(), scene, 6);
    scene.boxes.push_back(b);
  }
  const json planes = array_of("planes");
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const std::string where = fmt::format("planes[{}]", i);
    const json& p = planes[i];
    if (!p.contains("origin") || !p.contains("u") || !p.contains("v"))
      file.fail(where, "needs \"origin\", \"u\", \"v\"");
    Plane pl;
    pl.origin = file.vec3(p["origin"], where + ".origin");
    pl.u_axis = file.vec3(p["u"], where + ".u");
    pl.v_axis = file.vec3(p["v"], where + ".v");
    const Eigen::Vector3f n = pl.u_axis.cross(pl.v_axis);
    if (n.norm() < 1e-6f) file.fail(where, "\"u\" and \"v\" must span a plane");
    pl.normal = n.normalized();
    // Dual basis of (u, v) within the plane: a = u_dual·r, b = v_dual·r for r = a·u + b·v.
    Eigen::Matrix<float, 3, 2> basis;
    basis << pl.u_axis, pl.v_axis;
    const Eigen::Matrix<float, 2, 3> dual = (basis.transpose() * basis).inverse() * basis.transpose();
    pl.u_dual = dual.row(0).transpose();
    pl.v_dual = dual.row(1).transpose();
    pl.surface = static_cast<int>(scene.surfaces.size());
    scene.object_names.push_back(p.value("name", where));
    add_faces(file, p, where, static_cast<int>(scene.object_names.size() - 1), specs.size(), scene, 1);
    scene.planes.push_back(pl);
  }
  if (j.contains("paths")) {
    const json& p = j["paths"];
    if (p.contains("center")) scene.path_center = file.vec3(p["center"], "paths.center").cast<double>();
    scene.path_radius_m = file.number(p, "radius_m", "paths", scene.path_radius_m);
  }
  return scene;
}

}  // namespace vkvio::sim
