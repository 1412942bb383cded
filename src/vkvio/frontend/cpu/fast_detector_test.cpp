// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/fast_detector.hpp"

#include <gtest/gtest.h>

#include <opencv2/features2d.hpp>
#include <set>
#include <tuple>

#include "vkvio/frontend/cpu/grid_detector.hpp"
#include "vkvio/frontend/cpu/test_frames.hpp"

namespace vkvio::frontend::cpu {
namespace {

using CornerSet = std::set<std::tuple<int, int, int>>;  // (x, y, score)

CornerSet opencv_fast(const cv::Mat& image, int threshold, bool nonmax) {
  std::vector<cv::KeyPoint> keypoints;
  cv::FAST(image, keypoints, threshold, nonmax, cv::FastFeatureDetector::TYPE_9_16);
  CornerSet set;
  for (const cv::KeyPoint& k : keypoints) {
    set.emplace(static_cast<int>(k.pt.x), static_cast<int>(k.pt.y), static_cast<int>(k.response));
  }
  return set;
}

CornerSet as_set(const std::vector<FastCorner>& corners, int min_score = 0) {
  CornerSet set;
  for (const FastCorner& c : corners) {
    if (c.score >= min_score) set.emplace(c.x, c.y, c.score);
  }
  return set;
}

TEST(FastScore, SinglePeakScoresItsContrastMinusOne) {
  Image8 image(7, 7, 20);
  image(3, 3) = 120;  // every circle pixel is 100 darker: a corner up to threshold 99
  EXPECT_EQ(fast_score(image.view(), 3, 3), 99);
  Image8 flat(7, 7, 50);
  EXPECT_EQ(fast_score(flat.view(), 3, 3), -1);
}

TEST(FastScore, EightContiguousPixelsAreNotACorner) {
  Image8 image(7, 7, 100);
  for (int k = 0; k < 8; ++k) image(3 + kFastCircle[k][0], 3 + kFastCircle[k][1]) = 200;
  EXPECT_LT(fast_score(image.view(), 3, 3), 0);
  image(3 + kFastCircle[8][0], 3 + kFastCircle[8][1]) = 150;  // nine now; the weakest is 50 brighter
  EXPECT_EQ(fast_score(image.view(), 3, 3), 49);
}

// Runs cv::FAST on every cell (the sub-image Basalt hands it) and on the whole frame and compares
// positions and scores, with and without NMS, at Basalt's four thresholds; and checks that our
// cell candidates at the lowest threshold, cut at t, are exactly cv::FAST's output at t.
void expect_fast_parity(const std::filesystem::path& path, int cell_px) {
  const cv::Mat image = test::read_grey8(path);
  ASSERT_FALSE(image.empty());
  const ImageView<const uint8_t> view = test::view_of(image);
  const CellGrid grid = make_cell_grid(image.cols, image.rows, cell_px);
  Image<int16_t> scratch;
  int total_corners = 0;
  for (int threshold : {40, 20, 10, 5}) {
    EXPECT_EQ(as_set(fast_detect(view, threshold, true)), opencv_fast(image, threshold, true))
        << path << " whole image, threshold " << threshold;
  }
  for (int cell = 0; cell < grid.num_cells(); ++cell) {
    const int cx = grid.cell_x(cell);
    const int cy = grid.cell_y(cell);
    const cv::Mat sub = image(cv::Rect(cx, cy, cell_px, cell_px));
    const ImageView<const uint8_t> sub_view = view.sub(cx, cy, cell_px, cell_px);
    const std::vector<FastCorner> candidates = cell_candidates(view, cx, cy, cell_px, 5, scratch);
    for (int threshold : {40, 20, 10, 5}) {
      const CornerSet expected = opencv_fast(sub, threshold, true);
      total_corners += static_cast<int>(expected.size());
      ASSERT_EQ(as_set(fast_detect(sub_view, threshold, true)), expected)
          << path << " cell " << cell << " threshold " << threshold << " (NMS on)";
      CornerSet shifted;
      for (const auto& [x, y, s] : expected) shifted.emplace(x + cx, y + cy, s);
      ASSERT_EQ(as_set(candidates, threshold), shifted) << path << " cell " << cell << " threshold " << threshold;

      // Without NMS OpenCV reports every corner with response 0; our score must reach the threshold.
      const CornerSet expected_all = opencv_fast(sub, threshold, false);
      const std::vector<FastCorner> all = fast_detect(sub_view, threshold, false);
      ASSERT_EQ(as_set(all), expected_all) << path << " cell " << cell << " threshold " << threshold << " (NMS off)";
      for (const FastCorner& c : all) ASSERT_GE(fast_score(sub_view, c.x, c.y), threshold);
    }
  }
  EXPECT_GT(total_corners, 100) << path << ": too few corners for the comparison to mean anything";
}

TEST(FastDetector, MatchesOpenCvOnRealEuRoCFramesPerCell) {
  const auto cam0 = test::list_pngs(test::euroc_cam_dir(0));
  const auto cam1 = test::list_pngs(test::euroc_cam_dir(1));
  ASSERT_EQ(cam0.size(), vkvio::test::kRealEurocFrames);
  ASSERT_EQ(cam1.size(), vkvio::test::kRealEurocFrames);
  for (const auto& path : {cam0[0], cam0[6], cam1[11]}) expect_fast_parity(path, 50);
}

// KITTI's 30 px cells (basalt_kitti_config.json) on EuRoC frames: the real KITTI frames this ran on
// are not in the repository; 752 = 25 x 30 + 2 leaves a partial column of cells as 1242 did.
TEST(FastDetector, MatchesOpenCvOnRealFramesWithThirtyPixelCells) {
  const auto cam0 = test::list_pngs(test::euroc_cam_dir(0));
  const auto cam1 = test::list_pngs(test::euroc_cam_dir(1));
  for (const auto& path : {cam1.at(3), cam0.at(9)}) expect_fast_parity(path, 30);
}

TEST(FastDetector, TinyImagesHaveNoCorners) {
  for (int size : {1, 3, 6, 7}) {
    Image8 image(size, size, 0);
    if (size == 7) image(3, 3) = 255;
    const auto corners = fast_detect(image.view(), 5, true);
    EXPECT_EQ(corners.size(), size == 7 ? 1u : 0u) << size;
  }
}

}  // namespace
}  // namespace vkvio::frontend::cpu
