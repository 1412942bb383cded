// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/patch_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vkvio/frontend/cpu/grid_detector.hpp"
#include "vkvio/frontend/cpu/test_frames.hpp"

namespace vkvio::frontend::cpu {
namespace {

// Keys' cubic convolution (a = −0.5) in double, evaluated exactly at the warped position: OpenCV's
// warpAffine/remap quantise the sub-pixel position to 1/32 px, too coarse for a 0.02 px check.
double cubic_weight(double t) {
  t = std::abs(t);
  if (t < 1) return (1.5 * t - 2.5) * t * t + 1;
  if (t < 2) return ((-0.5 * t + 2.5) * t - 4) * t + 2;
  return 0;
}

double sample_cubic(const Image16& image, double x, double y) {
  const int ix = static_cast<int>(std::floor(x));
  const int iy = static_cast<int>(std::floor(y));
  double acc = 0;
  for (int j = -1; j <= 2; ++j) {
    const int yy = std::clamp(iy + j, 0, image.height() - 1);
    const double wy = cubic_weight(y - (iy + j));
    for (int i = -1; i <= 2; ++i) {
      const int xx = std::clamp(ix + i, 0, image.width() - 1);
      acc += wy * cubic_weight(x - (ix + i)) * image(xx, yy);
    }
  }
  return acc;
}

/// target(p') = source(p) with p' = R(θ)(p − c) + c + t, i.e. content moved by the rigid motion.
Image16 warp_rigid(const Image16& source, double theta, const Eigen::Vector2d& center, const Eigen::Vector2d& t) {
  Image16 target(source.width(), source.height());
  const double c = std::cos(theta), s = std::sin(theta);
  for (int y = 0; y < target.height(); ++y) {
    for (int x = 0; x < target.width(); ++x) {
      const double qx = x - center.x() - t.x(), qy = y - center.y() - t.y();
      const double sx = c * qx + s * qy + center.x();  // Rᵀ q + c
      const double sy = -s * qx + c * qy + center.y();
      target(x, y) = static_cast<uint16_t>(std::clamp(std::lround(sample_cubic(source, sx, sy)), 0L, 65535L));
    }
  }
  return target;
}

Eigen::Vector2f moved(const Eigen::Vector2f& p, double theta, const Eigen::Vector2d& center, const Eigen::Vector2d& t) {
  const Eigen::Vector2d q = p.cast<double>() - center;
  const Eigen::Vector2d r(std::cos(theta) * q.x() - std::sin(theta) * q.y(), std::sin(theta) * q.x() + std::cos(theta) * q.y());
  return (r + center + t).cast<float>();
}

class PatchTrackerOnEuRoC : public ::testing::Test {
 protected:
  virtual double blur_sigma_px() const { return 0; }

  void SetUp() override {
    VKVIO_REQUIRE_SHARED_DATA();
    image_ = test::read_image16(test::list_pngs(test::euroc_cam_dir(0)).at(0));
    if (blur_sigma_px() > 0) {
      cv::Mat m(image_.height(), image_.width(), CV_16UC1, image_.data());
      cv::GaussianBlur(m, m, cv::Size(0, 0), blur_sigma_px());
    }
    Image8 u8;
    shift_to_u8(image_.view(), u8);
    const CellGrid grid = make_cell_grid(image_.width(), image_.height(), 50);
    Image<int16_t> scratch;
    DetectionFilter filter{image_.width(), image_.height(), 40, 0, {}};  // away from the border
    for (int cell = 0; cell < grid.num_cells(); ++cell) {
      for (const FastCorner& c : detect_cell_keypoints(u8.view(), grid.cell_x(cell), grid.cell_y(cell), config_, filter, scratch)) {
        points_.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
      }
    }
    ASSERT_GE(points_.size(), 20u);
  }

  /// Tracks every point into `target` and returns the sorted errors against the known motion.
  std::vector<float> track_errors(const Image16& target, double theta, const Eigen::Vector2d& center,
                                  const Eigen::Vector2d& t, int& failures) {
    const ImagePyramid ref = build_pyramid(image_, config_.pyramid_levels);
    const ImagePyramid tgt = build_pyramid(target, config_.pyramid_levels);
    std::vector<float> errors;
    failures = 0;
    for (const Eigen::Vector2f& p : points_) {
      const auto result = track_point(ref, tgt, p, p, config_);
      if (!result) {
        ++failures;
        continue;
      }
      errors.push_back((*result - moved(p, theta, center, t)).norm());
    }
    std::sort(errors.begin(), errors.end());
    return errors;
  }

  struct Stats {
    float median = 0, p90 = 0;
    int tracked = 0, failed = 0;
  };
  Stats run(double theta, const Eigen::Vector2d& center, const Eigen::Vector2d& t) {
    const Image16 target = warp_rigid(image_, theta, center, t);
    Stats stats;
    const std::vector<float> errors = track_errors(target, theta, center, t, stats.failed);
    stats.tracked = static_cast<int>(errors.size());
    if (!errors.empty()) {
      stats.median = errors[errors.size() / 2];
      stats.p90 = errors[errors.size() * 9 / 10];
    }
    std::printf("blur %.1f, rotation %.1f deg, translation (%.2f, %.2f): %d tracked, %d failed, median %.4f px, "
                "p90 %.4f px\n",
                blur_sigma_px(), theta * 180 / M_PI, t.x(), t.y(), stats.tracked, stats.failed, stats.median, stats.p90);
    return stats;
  }

  FrontendConfig config_;
  Image16 image_;
  std::vector<Eigen::Vector2f> points_;
};

/// The same real image smoothed (σ = 2 px) so that bilinear interpolation describes it well.
class PatchTrackerOnSmoothedEuRoC : public PatchTrackerOnEuRoC {
 protected:
  double blur_sigma_px() const override { return 2.0; }
};

// Integer shifts make the target exactly the shifted image, so the cost has an exact zero: the
// tracker must land on it (5 iterations leave a few edge-like patches short of it: hence p90).
TEST_F(PatchTrackerOnEuRoC, RecoversIntegerTranslations) {
  for (const Eigen::Vector2d& t : {Eigen::Vector2d(2, 1), Eigen::Vector2d(-5, 3)}) {
    const Stats s = run(0, Eigen::Vector2d::Zero(), t);
    EXPECT_LE(s.failed, static_cast<int>(points_.size()) / 20);
    EXPECT_LE(s.median, 0.005f);
    EXPECT_LE(s.p90, 0.05f);
  }
}

// Sub-pixel motion of the raw real image. The bound is not 0.02 px: the template samples sit at
// half-pixel positions (Pattern51 around integer FAST corners) where bilinear interpolation
// smooths most, while the target samples sit at other fractions; on sharp real texture this biases
// the optimum by ~0.05 px (the same model and bias as Basalt's). The smoothed test below shows
// the bias shrinking as the texture gets smoother, i.e. it is the image model, not the solver.
TEST_F(PatchTrackerOnEuRoC, RecoversSubPixelTranslationsAndRotations) {
  const Eigen::Vector2d center(376, 240);
  const std::vector<std::pair<double, Eigen::Vector2d>> motions = {
      {0, {0.3, -0.2}}, {0, {2.37, 1.61}}, {0, {-6.45, 4.18}}, {1.0 * M_PI / 180, {0.7, -0.4}}, {-3.0 * M_PI / 180, {0.7, -0.4}}};
  for (const auto& [theta, t] : motions) {
    const Stats s = run(theta, center, t);
    EXPECT_LE(s.failed, static_cast<int>(points_.size()) / 8);
    EXPECT_LE(s.median, 0.065f);
    EXPECT_LE(s.p90, 0.11f);
  }
}

TEST_F(PatchTrackerOnSmoothedEuRoC, RecoversSubPixelTranslationsAndRotations) {
  const Eigen::Vector2d center(376, 240);
  const std::vector<std::pair<double, Eigen::Vector2d>> motions = {
      {0, {0.3, -0.2}}, {0, {2.37, 1.61}}, {0, {-6.45, 4.18}}, {1.0 * M_PI / 180, {0.7, -0.4}}, {-3.0 * M_PI / 180, {0.7, -0.4}}};
  for (const auto& [theta, t] : motions) {
    const Stats s = run(theta, center, t);
    EXPECT_LE(s.failed, static_cast<int>(points_.size()) / 20);
    EXPECT_LE(s.median, 0.025f);
    EXPECT_LE(s.p90, 0.07f);
  }
}

TEST_F(PatchTrackerOnEuRoC, RejectsPointsPushedOutOfTheImage) {
  const ImagePyramid ref = build_pyramid(image_, config_.pyramid_levels);
  // Content moved 60 px left: points within 60 px of the left border leave the image.
  const Image16 target = warp_rigid(image_, 0, Eigen::Vector2d::Zero(), Eigen::Vector2d(-60, 0));
  const ImagePyramid tgt = build_pyramid(target, config_.pyramid_levels);
  int checked = 0;
  for (const Eigen::Vector2f& p : points_) {
    if (p.x() >= 58) continue;
    ++checked;
    EXPECT_FALSE(track_point(ref, tgt, p, p + Eigen::Vector2f(-60, 0), config_).has_value()) << p.transpose();
  }
  EXPECT_GT(checked, 0);
  // A guess outside the image is refused before tracking.
  EXPECT_FALSE(track_point(ref, ref, points_[0], Eigen::Vector2f(-1, 100), config_).has_value());
  EXPECT_FALSE(track_point(ref, ref, points_[0], Eigen::Vector2f(100, 480), config_).has_value());
}

TEST_F(PatchTrackerOnEuRoC, RejectsOccludedPoints) {
  const ImagePyramid ref = build_pyramid(image_, config_.pyramid_levels);
  // Cover each point with a 31×31 block of other real texture from the same image, far away.
  int rejected = 0;
  int total = 0;
  Image16 target = image_;
  std::vector<Eigen::Vector2f> occluded;
  for (const Eigen::Vector2f& p : points_) {
    const int px = static_cast<int>(p.x()), py = static_cast<int>(p.y());
    if (px < 60 || py < 60 || px >= image_.width() - 60 || py >= image_.height() - 60) continue;
    const int sx = image_.width() - 1 - px, sy = image_.height() - 1 - py;  // point mirror through the centre
    if (std::abs(sx - px) < 60 && std::abs(sy - py) < 60) continue;
    for (int dy = -15; dy <= 15; ++dy) {
      for (int dx = -15; dx <= 15; ++dx) target(px + dx, py + dy) = image_(sx + dx, sy + dy);
    }
    occluded.push_back(p);
  }
  const ImagePyramid tgt = build_pyramid(target, config_.pyramid_levels);
  for (const Eigen::Vector2f& p : occluded) {
    ++total;
    rejected += !track_point(ref, tgt, p, p, config_).has_value();
  }
  std::printf("occluded: %d of %d rejected\n", rejected, total);
  ASSERT_GE(total, 20);
  EXPECT_GE(rejected, total * 9 / 10);
}

// The backward pass's templates are those the next forward pass needs: reusing them must give
// bit-identical tracks.
TEST_F(PatchTrackerOnEuRoC, ReusedTemplatesGiveIdenticalTracks) {
  const ImagePyramid a = build_pyramid(image_, config_.pyramid_levels);
  const ImagePyramid b = build_pyramid(warp_rigid(image_, 0, Eigen::Vector2d::Zero(), {1.3, 0.4}), config_.pyramid_levels);
  const ImagePyramid c = build_pyramid(warp_rigid(image_, 0, Eigen::Vector2d::Zero(), {2.5, -0.7}), config_.pyramid_levels);
  int compared = 0;
  for (const Eigen::Vector2f& p : points_) {
    PointTemplates on_b;
    const auto in_b = track_point(a, b, p, p, config_, nullptr, &on_b);
    if (!in_b) continue;
    ASSERT_EQ(on_b.levels.size(), static_cast<std::size_t>(config_.pyramid_levels) + 1);
    PointTemplates reused_out, fresh_out;
    const auto reused = track_point(b, c, *in_b, *in_b, config_, &on_b, &reused_out);
    const auto fresh = track_point(b, c, *in_b, *in_b, config_, nullptr, &fresh_out);
    ASSERT_EQ(reused.has_value(), fresh.has_value());
    if (reused) {
      ASSERT_EQ(*reused, *fresh);
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);
}

TEST(PatchTracker, IdenticalImagesGiveTheSamePosition) {
  Image16 image(64, 64);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) image(x, y) = static_cast<uint16_t>(20000 + 8000 * std::sin(x * 0.4) * std::cos(y * 0.3));
  }
  FrontendConfig config;
  config.pyramid_levels = 2;
  const ImagePyramid pyramid = build_pyramid(image, 2);
  const auto result = track_point(pyramid, pyramid, Eigen::Vector2f(31.5f, 30.25f), Eigen::Vector2f(31.5f, 30.25f), config);
  ASSERT_TRUE(result.has_value());
  EXPECT_NEAR(result->x(), 31.5f, 1e-3f);
  EXPECT_NEAR(result->y(), 30.25f, 1e-3f);
}

TEST(PatchTracker, BlackPatchIsInvalid) {
  Image16 image(64, 64, 0);
  PatchTemplate patch;
  EXPECT_FALSE(build_patch_template(image, Eigen::Vector2f(30, 30), kPattern51, patch));
}

}  // namespace
}  // namespace vkvio::frontend::cpu
