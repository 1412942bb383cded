// SPDX-License-Identifier: BSD-3-Clause
// Checks of the sub-pixel synthesis itself, so that the KLT accuracy test measures the tracker and
// not its input: integer moves are exact copies, and a tracker whose samples are the same
// band-limited interpolant (instead of Basalt's bilinear ones) recovers sub-pixel moves to
// ~0.001 px, i.e. reference and moved image are consistent views of one continuous scene.
#include "vkvio/frontend/cpu/subpixel_synthesis.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>

#include "vkvio/frontend/cpu/test_frames.hpp"
#include "vkvio/frontend/patch_pattern.hpp"

namespace vkvio::frontend::cpu {
namespace {

cv::Mat euroc_scene() {
  const cv::Mat grey8 = test::read_grey8(test::list_pngs(test::euroc_cam_dir(0)).at(0));
  return test::to_mat(test::to_image16(grey8(cv::Rect(16, 0, 720, 480)).clone()));
}

TEST(SubPixelSynthesis, IntegerMovesAreExactCopiesInsideTheImage) {
  const cv::Mat scene = euroc_scene();
  const cv::Mat moved = test::move_scene(scene, 0, 0, 0, 2, 1);
  double max_diff = 0;
  for (int y = 10; y < scene.rows - 10; ++y) {
    for (int x = 10; x < scene.cols - 10; ++x) {
      max_diff =
          std::max(max_diff, std::abs(static_cast<double>(moved.at<float>(y, x) - scene.at<float>(y - 1, x - 2))));
    }
  }
  EXPECT_LT(max_diff, 0.05);  // of 65535: float rounding of the DFT only
}

/// Values of the band-limited interpolant of a 48×48 tile around a corner at points that share one
/// fractional offset (all pattern points of one Gauss–Newton step do): one Fourier shift per offset.
class BandLimitedSampler {
 public:
  BandLimitedSampler(const cv::Mat& image, int cx, int cy) : x0_(cx - kHalf), y0_(cy - kHalf) {
    image(cv::Rect(x0_, y0_, 2 * kHalf, 2 * kHalf)).copyTo(tile_);
  }
  double at(double x, double y) {
    const double fx = x - std::floor(x), fy = y - std::floor(y);
    if (fx != fx_ || fy != fy_) {
      fx_ = fx;
      fy_ = fy;
      shifted_ = test::move_scene(tile_, 0, 0, 0, -fx, -fy);  // pixel (i, j) now holds (i + fx, j + fy)
    }
    return shifted_.at<float>(static_cast<int>(std::floor(y)) - y0_, static_cast<int>(std::floor(x)) - x0_);
  }

 private:
  static constexpr int kHalf = 24;
  int x0_, y0_;
  double fx_ = -1, fy_ = -1;
  cv::Mat tile_, shifted_;
};

/// Basalt's level-0 update (Pattern51, mean-normalised residuals, central-difference template
/// Jacobian, inverse compositional), translation only, with band-limited instead of bilinear samples.
Eigen::Vector2d track_band_limited(const cv::Mat& ref, const cv::Mat& target, const Eigen::Vector2i& corner) {
  const PatchPattern& pattern = kPattern51;
  const int n = pattern.num_points;
  BandLimitedSampler r(ref, corner.x(), corner.y()), t(target, corner.x(), corner.y());
  std::vector<double> v(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector2d> g(static_cast<std::size_t>(n));
  double sum = 0;
  Eigen::Vector2d sum_g = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double x = corner.x() + pattern.offsets_px[i].x, y = corner.y() + pattern.offsets_px[i].y;
    v[i] = r.at(x, y);
    g[i] = {0.5 * (r.at(x + 1, y) - r.at(x - 1, y)), 0.5 * (r.at(x, y + 1) - r.at(x, y - 1))};
    sum += v[i];
    sum_g += g[i];
  }
  std::vector<Eigen::Vector2d> jac(v.size());
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) {
    jac[i] = (n / sum) * (g[i] - v[i] / sum * sum_g);
    hessian += jac[i] * jac[i].transpose();
  }
  Eigen::Vector2d p = corner.cast<double>();
  for (int iteration = 0; iteration < 20; ++iteration) {
    std::vector<double> w(v.size());
    double target_sum = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      w[i] = t.at(p.x() + pattern.offsets_px[i].x, p.y() + pattern.offsets_px[i].y);
      target_sum += w[i];
    }
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) b += jac[i] * (n * w[i] / target_sum - n * v[i] / sum);
    p -= hessian.ldlt().solve(b);
  }
  return p;
}

TEST(SubPixelSynthesis, ABandLimitedTrackerRecoversSubPixelMovesExactly) {
  const cv::Mat scene = euroc_scene();
  cv::Mat grey8;
  scene.convertTo(grey8, CV_8U, 1.0 / 256);
  std::vector<cv::KeyPoint> corners;
  cv::FAST(grey8, corners, 40, true);
  const cv::Mat ref = test::render_moved(scene, 0, 0, 0, 0, 0, 0);
  for (const Eigen::Vector2d& shift : {Eigen::Vector2d(0.3, 0), Eigen::Vector2d(0, 0.5), Eigen::Vector2d(0.7, 0.2)}) {
    const cv::Mat target = test::render_moved(scene, 0, 0, 0, shift.x(), shift.y(), 0);
    std::vector<double> errors;
    for (std::size_t k = 0; k < corners.size(); k += 8) {  // every 8th: ~56 corners over the image
      const Eigen::Vector2i c(static_cast<int>(corners[k].pt.x), static_cast<int>(corners[k].pt.y));
      if (c.x() < 40 || c.y() < 40 || c.x() >= scene.cols - 40 || c.y() >= scene.rows - 40) continue;
      errors.push_back((track_band_limited(ref, target, c) - c.cast<double>() - shift).norm());
    }
    ASSERT_GE(errors.size(), 50u);
    std::sort(errors.begin(), errors.end());
    const double median = errors[errors.size() / 2], p90 = errors[errors.size() * 9 / 10];
    std::printf("band-limited tracker, shift (%.1f, %.1f): %zu corners, median %.4f px, p90 %.4f px\n", shift.x(),
                shift.y(), errors.size(), median, p90);
    // Measured 0.0004–0.0006 px median (float DFTs, the 48×48 tile's own border); Basalt's
    // bilinear samples in the same update on the same images: ~0.018 px.
    EXPECT_LE(median, 0.002);
    EXPECT_LE(p90, 0.01);
  }
}

}  // namespace
}  // namespace vkvio::frontend::cpu
