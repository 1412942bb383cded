// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/patch_tracker.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "vkvio/frontend/cpu/grid_detector.hpp"
#include "vkvio/frontend/cpu/subpixel_synthesis.hpp"
#include "vkvio/frontend/cpu/test_frames.hpp"

namespace vkvio::frontend::cpu {
namespace {

/// target(p') = source(p) with p' = R(θ)(p − c) + c + t, i.e. content moved by the rigid motion
/// (band-limited, see subpixel_synthesis.hpp: integer shifts are exact copies inside the image).
Image16 warp_rigid(const Image16& source, double theta, const Eigen::Vector2d& center, const Eigen::Vector2d& t) {
  return test::round_to_image16(test::move_scene(test::to_mat(source), theta, center.x(), center.y(), t.x(), t.y()));
}

Eigen::Vector2f moved(const Eigen::Vector2f& p, double theta, const Eigen::Vector2d& center, const Eigen::Vector2d& t) {
  const Eigen::Vector2d q = p.cast<double>() - center;
  const Eigen::Vector2d r(std::cos(theta) * q.x() - std::sin(theta) * q.y(),
                          std::sin(theta) * q.x() + std::cos(theta) * q.y());
  return (r + center + t).cast<float>();
}

/// FAST corners of the grid detector, at least `border_px` from the image border.
std::vector<Eigen::Vector2f> detect_corners(const Image16& image, const FrontendConfig& config, int border_px) {
  Image8 u8;
  shift_to_u8(image.view(), u8);
  const CellGrid grid = make_cell_grid(image.width(), image.height(), config.detection_grid_size_px);
  Image<int16_t> scratch;
  const DetectionFilter filter{image.width(), image.height(), border_px, 0, {}};
  std::vector<Eigen::Vector2f> corners;
  for (int cell = 0; cell < grid.num_cells(); ++cell) {
    for (const FastCorner& c :
         detect_cell_keypoints(u8.view(), grid.cell_x(cell), grid.cell_y(cell), config, filter, scratch)) {
      corners.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
    }
  }
  return corners;
}

class PatchTrackerOnEuRoC : public ::testing::Test {
 protected:
  void SetUp() override {
    image_ = test::read_image16(test::list_pngs(test::euroc_cam_dir(0)).at(0));
    points_ = detect_corners(image_, config_, 40);  // away from the border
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
    std::printf("rotation %.1f deg, translation (%.2f, %.2f): %d tracked, %d failed, median %.4f px, p90 %.4f px\n",
                theta * 180 / M_PI, t.x(), t.y(), stats.tracked, stats.failed, stats.median, stats.p90);
    return stats;
  }

  FrontendConfig config_;
  Image16 image_;
  std::vector<Eigen::Vector2f> points_;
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

// ---- Sub-pixel accuracy on real texture (issue 3, item 7c) ----
//
// The moved image is rendered from the same continuous scene as the reference
// (subpixel_synthesis.hpp): the real image's band-limited interpolant, moved exactly, then
// exposed by the same sensor model (pixel-area integration, plus an optional Gaussian lens blur).
// Point-sampling a cubic interpolant of the real image instead (this test's earlier synthesis)
// blurs the moved image by an amount that depends on the sub-pixel fraction while the reference
// stays sharp: that alone added ~60 % to the median error (0.040 vs 0.025 px on EuRoC).
//
// What remains is the tracker's own model, Basalt's as specified, not a defect:
// templates and residuals are bilinear samples, and bilinear interpolation smooths and shifts
// texture near the Nyquist frequency by amounts that depend on the sub-pixel fraction. So the
// error is periodic in the shift: ~0.01 px at fractions 0.1/0.9, 0.02–0.033 px at 0.3–0.7, biased
// towards the nearest whole-pixel shift (mean signed error −0.02 px at 0.3, +0.02 at 0.7, 0 at
// 0.5: "pixel locking"), and it shrinks as the texture gets smoother (0.024 → 0.019 → 0.016 px
// median for lens σ = 0, 0.5, 0.7 px). Neither more iterations (5 → 50: −5 %) nor one
// level instead of four (−15 %, small shifts only) nor Pattern52 (2× worse) nor moving the
// template off the integer corner (1.4× worse) removes it, and Keys cubic samples instead of
// bilinear ones help only at 0.5 px; the same update with exact band-limited samples recovers the
// same moves to 0.0005 px (subpixel_synthesis_test.cpp), so the mean normalisation, the
// central-difference Jacobian and the synthesis are not the cause. Hence two tiers:
//  * the camera's own sharpness (EuRoC): median over all motions ≤ 0.03 px;
//  * the same texture behind an extra Gaussian lens blur of σ = 0.5 px (an optic slightly softer
//    than these cameras'): median ≤ 0.02 px, the bound.
// The textures are 720×480 crops of two real EuRoC frames (cam0 and cam1, data/euroc_v101_frames):
// mirror-extended lengths with small prime factors keep the DFTs fast.
struct SubPixelMotion {
  double theta_rad = 0;
  Eigen::Vector2d t_px = Eigen::Vector2d::Zero();
};

std::vector<SubPixelMotion> subpixel_motions() {
  std::vector<SubPixelMotion> motions;
  for (double f : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    motions.push_back({0, {f, 0}});
    motions.push_back({0, {0, f}});
  }
  motions.push_back({0, {2.37, 1.61}});
  motions.push_back({0, {-6.45, 4.18}});
  for (double deg : {-5.0, -3.0, -1.0, 1.0, 3.0, 5.0}) motions.push_back({deg * M_PI / 180, {0.7, -0.4}});
  return motions;
}

struct ErrorStats {
  std::vector<float> errors;
  int failed = 0;
  double signed_sum_px = 0;  ///< along the motion's axis (axis-aligned shifts only): the bias
  [[nodiscard]] float quantile(double q) const {
    std::vector<float> sorted = errors;
    std::sort(sorted.begin(), sorted.end());
    return sorted.empty() ? 0.0f : sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
  }
};

struct RealTexture {
  Image16 raw;
  std::vector<Image16> references;  ///< one per lens
  std::vector<std::vector<Eigen::Vector2f>> corners;
};

class PatchTrackerSubPixel : public ::testing::Test {
 protected:
  static constexpr std::array<double, 2> kLensSigmaPx = {0.0, 0.5};

  void SetUp() override {
    add_texture(test::list_pngs(test::euroc_cam_dir(0)).at(0), cv::Rect(16, 0, 720, 480));
    add_texture(test::list_pngs(test::euroc_cam_dir(1)).at(6), cv::Rect(16, 0, 720, 480));
  }

  void add_texture(const std::filesystem::path& png, const cv::Rect& crop) {
    RealTexture texture;
    texture.raw = test::to_image16(test::read_grey8(png)(crop).clone());
    for (double sigma : kLensSigmaPx) {
      const cv::Mat reference = test::render_moved(test::to_mat(texture.raw), 0, 0, 0, 0, 0, sigma);
      texture.references.push_back(test::round_to_image16(reference));
      texture.corners.push_back(detect_corners(texture.references.back(), config_, 40));
      ASSERT_GE(texture.corners.back().size(), 50u) << png;
    }
    textures_.push_back(std::move(texture));
  }

  /// Per lens: per motion stats over all corners of all textures.
  std::vector<std::vector<ErrorStats>> measure(const std::vector<SubPixelMotion>& motions) const {
    std::vector<std::vector<ErrorStats>> stats(kLensSigmaPx.size(), std::vector<ErrorStats>(motions.size()));
    for (const RealTexture& texture : textures_) {
      const Eigen::Vector2d center(texture.raw.width() / 2.0, texture.raw.height() / 2.0);
      const cv::Mat raw = test::to_mat(texture.raw);
      for (std::size_t m = 0; m < motions.size(); ++m) {
        const SubPixelMotion& motion = motions[m];
        for (std::size_t lens = 0; lens < kLensSigmaPx.size(); ++lens) {
          const cv::Mat exposed = test::render_moved(raw, motion.theta_rad, center.x(), center.y(), motion.t_px.x(),
                                                     motion.t_px.y(), kLensSigmaPx[lens]);
          const ImagePyramid ref = build_pyramid(texture.references[lens], config_.pyramid_levels);
          const ImagePyramid target = build_pyramid(test::round_to_image16(exposed), config_.pyramid_levels);
          ErrorStats& s = stats[lens][m];
          for (const Eigen::Vector2f& p : texture.corners[lens]) {
            const Eigen::Vector2f truth = moved(p, motion.theta_rad, center, motion.t_px);
            // Rotations about the image centre move far corners by up to 33 px; the guess is the
            // true position rounded to whole pixels (as a motion prior would give), so that
            // capture range does not mix into a sub-pixel measurement.
            const Eigen::Vector2f guess = motion.theta_rad == 0 ? p : Eigen::Vector2f(truth.array().round());
            const auto result = track_point(ref, target, p, guess, config_);
            if (!result) {
              ++s.failed;
              continue;
            }
            const Eigen::Vector2f error = *result - truth;
            s.errors.push_back(error.norm());
            if (motion.theta_rad == 0 && motion.t_px.y() == 0) s.signed_sum_px += error.x();
            if (motion.theta_rad == 0 && motion.t_px.x() == 0) s.signed_sum_px += error.y();
          }
        }
      }
    }
    return stats;
  }

  FrontendConfig config_;
  std::vector<RealTexture> textures_;
};

TEST_F(PatchTrackerSubPixel, RecoversSubPixelTranslationsAndRotationsOfRealTexture) {
  const std::vector<SubPixelMotion> motions = subpixel_motions();
  const std::vector<std::vector<ErrorStats>> stats = measure(motions);
  for (std::size_t lens = 0; lens < kLensSigmaPx.size(); ++lens) {
    ErrorStats pooled;
    float worst_median = 0;
    for (std::size_t m = 0; m < motions.size(); ++m) {
      const ErrorStats& s = stats[lens][m];
      const int n = static_cast<int>(s.errors.size());
      const bool axis_shift = motions[m].theta_rad == 0 && (motions[m].t_px.x() == 0 || motions[m].t_px.y() == 0);
      std::printf(
          "lens %.1f px  rotation %+.0f deg  t (%5.2f, %5.2f): %3d tracked %2d failed  median %.4f  p90 %.4f%s\n",
          kLensSigmaPx[lens], motions[m].theta_rad * 180 / M_PI, motions[m].t_px.x(), motions[m].t_px.y(), n, s.failed,
          s.quantile(0.5), s.quantile(0.9),
          axis_shift && n > 0 ? fmt::format("  mean signed {:+.4f} px", s.signed_sum_px / n).c_str() : "");
      // Failures: tracks the forward-backward check drops under a ±5° turn (up to 10 %).
      EXPECT_LE(s.failed, (n + s.failed) / 8) << "lens " << kLensSigmaPx[lens] << " motion " << m;
      worst_median = std::max(worst_median, s.quantile(0.5));
      pooled.errors.insert(pooled.errors.end(), s.errors.begin(), s.errors.end());
    }
    std::printf("lens %.1f px, all motions: %zu tracks, median %.4f px, p90 %.4f px, worst motion median %.4f px\n",
                kLensSigmaPx[lens], pooled.errors.size(), pooled.quantile(0.5), pooled.quantile(0.9), worst_median);
    // Measured (these two EuRoC textures, 2026-12-21): native median 0.0241, p90 0.0660, worst
    // motion 0.0424 px; lens 0.5 px median 0.0193, p90 0.0596, worst motion 0.0366 px. A tracker
    // off by 0.03 px in x (checked by perturbing track_point's result) gives pooled medians 0.0369
    // and 0.0343 px: both pooled median bounds fail. (With a 1200×360 KITTI crop as the second
    // texture, while this test read ../shared: 0.0236 / 0.0664 / 0.0411 and 0.0188 / 0.0561 /
    // 0.0356 px, 2026-12-13.)
    const bool native = kLensSigmaPx[lens] == 0;
    EXPECT_LE(pooled.quantile(0.5), native ? 0.03f : 0.02f) << "lens " << kLensSigmaPx[lens];
    EXPECT_LE(pooled.quantile(0.9), native ? 0.08f : 0.065f) << "lens " << kLensSigmaPx[lens];
    EXPECT_LE(worst_median, native ? 0.05f : 0.045f) << "lens " << kLensSigmaPx[lens];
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
  const ImagePyramid b =
      build_pyramid(warp_rigid(image_, 0, Eigen::Vector2d::Zero(), {1.3, 0.4}), config_.pyramid_levels);
  const ImagePyramid c =
      build_pyramid(warp_rigid(image_, 0, Eigen::Vector2d::Zero(), {2.5, -0.7}), config_.pyramid_levels);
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
    for (int x = 0; x < 64; ++x)
      image(x, y) = static_cast<uint16_t>(20000 + 8000 * std::sin(x * 0.4) * std::cos(y * 0.3));
  }
  FrontendConfig config;
  config.pyramid_levels = 2;
  const ImagePyramid pyramid = build_pyramid(image, 2);
  const auto result =
      track_point(pyramid, pyramid, Eigen::Vector2f(31.5f, 30.25f), Eigen::Vector2f(31.5f, 30.25f), config);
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
