// SPDX-License-Identifier: BSD-3-Clause
// The renderer's geometry through every camera model: small white squares on a black background,
// each facing the camera at a known 3D point; the centroid of the rendered square must sit where
// the camera model projects its centre, to a small fraction of a pixel. A wrong bearing table,
// pose convention or sub-pixel offset moves it by a pixel or more.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "vkvio/io/calibration_io.hpp"
#include "vkvio/sim/renderer.hpp"
#include "vkvio/sim/scene.hpp"

namespace vkvio::sim {
namespace {

struct Target {
  Eigen::Vector2d predicted_px;  ///< the centroid of the square's image, from the camera model
  Eigen::Vector3d centre_cam;
};

/// The square's corners (origin, +u, +u+v, +v) as a target_scene() lays them out.
std::array<Eigen::Vector3d, 4> square_corners(const Eigen::Vector3d& centre, double side_m) {
  const Eigen::Vector3d n = centre.normalized();
  // Turned in its plane by an odd angle, so that the square's edges cross the sub-pixel sample
  // grid at every phase and the centroid does not inherit the grid's quantisation.
  const Eigen::Vector3d u0 = n.unitOrthogonal(), v0 = n.cross(u0);
  const Eigen::Vector3d u = (std::cos(0.41) * u0 + std::sin(0.41) * v0) * side_m;
  const Eigen::Vector3d v = n.cross(u);
  const Eigen::Vector3d o = centre - 0.5 * u - 0.5 * v;
  return {o, o + u, o + u + v, o + v};
}

/// Where the camera model puts the centroid of the square's image: its outline projected point by
/// point (edges curve under distortion) and the polygon's area centroid.
bool projected_centroid(const camera::CameraModel<double>& model, const std::array<Eigen::Vector3d, 4>& corners,
                        Eigen::Vector2d& centroid) {
  std::vector<Eigen::Vector2d> outline;
  for (int e = 0; e < 4; ++e) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d p = corners[e] + (corners[(e + 1) % 4] - corners[e]) * (i / 200.0);
      Eigen::Vector2d px;
      if (!model.project(p, px)) return false;
      outline.push_back(px);
    }
  }
  double area = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d& a = outline[i];
    const Eigen::Vector2d& b = outline[(i + 1) % outline.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    area += cross;
    cx += (a.x() + b.x()) * cross;
    cy += (a.y() + b.y()) * cross;
  }
  centroid = Eigen::Vector2d(cx, cy) / (3.0 * area);
  return true;
}

/// A black room around the camera with one small white square per target, facing the camera.
Scene target_scene(const std::vector<Target>& targets, double side_m) {
  Scene scene;
  scene.name = "targets";
  TextureSpec black{TextureKind::Constant, 8, 1, 32, 0, 0.0f};
  TextureSpec white = black;
  white.value = 255.0f;
  scene.textures = {std::make_shared<const Texture>(black), std::make_shared<const Texture>(white)};
  scene.room.min = Eigen::Vector3f::Constant(-20.0f);
  scene.room.max = Eigen::Vector3f::Constant(20.0f);
  scene.object_names.push_back("room");
  for (int f = 0; f < 6; ++f) scene.surfaces.push_back(Surface{0, 10.0f, 0, 0, 1.0f, 0});
  for (const Target& t : targets) {
    const Eigen::Vector3d n = t.centre_cam.normalized();
    const auto corners = square_corners(t.centre_cam, side_m);
    const Eigen::Vector3d u = corners[1] - corners[0], v = corners[3] - corners[0];
    Plane p;
    p.origin = corners[0].cast<float>();
    p.u_axis = u.cast<float>();
    p.v_axis = v.cast<float>();
    p.normal = n.cast<float>();
    const double s2 = side_m * side_m;
    p.u_dual = (u / s2).cast<float>();
    p.v_dual = (v / s2).cast<float>();
    p.surface = static_cast<int>(scene.surfaces.size());
    scene.object_names.push_back("target");
    scene.surfaces.push_back(Surface{1, 10.0f, 0, 0, 1.0f, static_cast<int>(scene.object_names.size() - 1)});
    scene.planes.push_back(p);
  }
  return scene;
}

struct CentroidErrors {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double max = 0.0;
};

/// Renders the targets through `rendered` and compares their centroids with where `model` puts them.
CentroidErrors measure(const camera::CameraModel<double>& model, const camera::CameraModel<double>& rendered, int width,
                       int height) {
  CentroidErrors out;
  // Targets at 2 m on a 5 × 4 grid of the image (where the model has a ray there).
  constexpr double kDistanceM = 2.0;
  constexpr double kSideM = 0.06;  // 6-12 px across: the centroid is measured to ~0.01 px
  std::vector<Target> targets;
  for (int gy = 0; gy < 4; ++gy) {
    for (int gx = 0; gx < 5; ++gx) {
      const Eigen::Vector2d px(width * (0.1 + 0.2 * gx), height * (0.12 + 0.25 * gy));
      Eigen::Vector3d bearing;
      if (!model.unproject(px, bearing)) continue;
      Target t;
      t.centre_cam = kDistanceM * bearing.normalized();
      if (!projected_centroid(model, square_corners(t.centre_cam, kSideM), t.predicted_px)) continue;
      targets.push_back(t);
    }
  }
  EXPECT_GE(targets.size(), 12u);
  const Scene scene = target_scene(targets, kSideM);
  const CameraRays rays(rendered, width, height, RenderQuality{3, 1});
  const std::vector<float> radiance = rays.render(scene, SE3d());
  for (const Target& t : targets) {
    const int r = 20;
    double sum = 0, sx = 0, sy = 0;
    const int cx = static_cast<int>(std::lround(t.predicted_px.x())),
              cy = static_cast<int>(std::lround(t.predicted_px.y()));
    for (int y = std::max(0, cy - r); y <= std::min(height - 1, cy + r); ++y) {
      for (int x = std::max(0, cx - r); x <= std::min(width - 1, cx + r); ++x) {
        const double w = radiance[static_cast<std::size_t>(y) * width + x];
        sum += w;
        sx += w * x;
        sy += w * y;
      }
    }
    EXPECT_GT(sum, 255.0 * 10) << "target at " << t.predicted_px.transpose() << " not rendered";
    const Eigen::Vector2d centroid(sx / sum, sy / sum);
    const Eigen::Vector2d error = centroid - t.predicted_px;
    out.mean += error / static_cast<double>(targets.size());
    out.max = std::max(out.max, error.norm());
  }
  return out;
}

void expect_targets_land_on_their_projection(const camera::CameraModel<double>& model, int width, int height,
                                             const std::string& what) {
  SCOPED_TRACE(what);
  const CentroidErrors e = measure(model, model, width, height);
  // 3×3 rays per pixel measure one target's centroid to ~0.03 px (the samples along its outline
  // fall in or out at random); a geometric error (a pixel-centre or pose convention, a bearing
  // table off by a sub-pixel step) is the same for every target and shows in the mean.
  std::printf("%s: centroid - model, mean (%.4f, %.4f) px, max %.4f px\n", what.c_str(), e.mean.x(), e.mean.y(), e.max);
  EXPECT_LT(e.mean.norm(), 0.02);
  EXPECT_LT(e.max, 0.12);
}

TEST(SimProjection, EveryShippedCalibrationsCamerasPutTargetsWhereTheirModelProjects) {
  const std::filesystem::path calib_dir = std::filesystem::path(VKVIO_SOURCE_DIR) / "data" / "calib";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(calib_dir)) {
    if (entry.path().extension() != ".json") continue;
    const camera::Calibration calib = io::load_calibration(entry.path());
    ++files;
    // The first camera of every rig (all models the rigs use: ds, kb4, pinhole-radtan8).
    expect_targets_land_on_their_projection(calib.cameras[0], calib.resolution[0].x(), calib.resolution[0].y(),
                                            entry.path().filename().string());
  }
  EXPECT_GE(files, 7);
}

TEST(SimProjection, PinholeEucmAndUcmPutTargetsWhereTheirModelProjects) {
  Eigen::VectorXd pinhole(4), eucm(6), ucm(5);
  pinhole << 420, 418, 320.5, 239.5;
  eucm << 380, 379, 321, 242, 0.62, 1.05;
  ucm << 500, 499, 318, 241, 0.7;
  expect_targets_land_on_their_projection(camera::CameraModel<double>(camera::CameraType::Pinhole, pinhole), 640, 480,
                                          "pinhole");
  expect_targets_land_on_their_projection(camera::CameraModel<double>(camera::CameraType::Eucm, eucm), 640, 480,
                                          "eucm");
  expect_targets_land_on_their_projection(camera::CameraModel<double>(camera::CameraType::Ucm, ucm), 640, 480, "ucm");
}

TEST(SimProjection, AGeometricErrorOfATenthOfAPixelIsCaught) {
  // The check itself: images rendered with the principal point 0.1 px off must fail the mean bound.
  Eigen::VectorXd pinhole(4);
  pinhole << 420, 418, 320.5, 239.5;
  const camera::CameraModel<double> model(camera::CameraType::Pinhole, pinhole);
  pinhole[2] += 0.1;
  const CentroidErrors e = measure(model, camera::CameraModel<double>(camera::CameraType::Pinhole, pinhole), 640, 480);
  EXPECT_NEAR(e.mean.x(), 0.1, 0.01);
  EXPECT_GT(e.mean.norm(), 0.02);
}

}  // namespace
}  // namespace vkvio::sim
