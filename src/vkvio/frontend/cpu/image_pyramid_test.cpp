// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/image_pyramid.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "vkvio/frontend/cpu/test_frames.hpp"

namespace vkvio::frontend::cpu {
namespace {

// The plain definition of Basalt's pyramid, written independently of the optimised code: the 2-D kernel
// w_i·w_j, reflect-101 by its closed form per axis, round half up.
int reflect_plain(int i, int n) {
  if (n == 1) return 0;
  for (;;) {
    if (i < 0) {
      i = -i;
    } else if (i > n - 1) {
      i = (n - 1) - (i - (n - 1));
    } else {
      return i;
    }
  }
}

Image16 downsample_plain(const Image16& src) {
  static constexpr int kW[5] = {1, 4, 6, 4, 1};
  Image16 dst(src.width() / 2, src.height() / 2);
  for (int r = 0; r < dst.height(); ++r) {
    for (int c = 0; c < dst.width(); ++c) {
      int64_t acc = 0;
      for (int j = -2; j <= 2; ++j) {
        for (int i = -2; i <= 2; ++i) {
          acc += int64_t{kW[i + 2]} * kW[j + 2] *
                 src(reflect_plain(2 * c + i, src.width()), reflect_plain(2 * r + j, src.height()));
        }
      }
      dst(c, r) = static_cast<uint16_t>((acc + 128) / 256);
    }
  }
  return dst;
}

Image16 random_image(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dist(0, 65535);
  Image16 image(w, h);
  for (auto& p : image.pixels()) p = static_cast<uint16_t>(dist(rng));
  return image;
}

TEST(ImagePyramid, MatchesThePlainDefinitionOnRandomImagesOfOddAndEvenSizes) {
  const std::vector<std::pair<int, int>> sizes = {{752, 480}, {751, 479}, {1242, 375}, {65, 33}, {13, 7}, {6, 6},
                                                  {5, 3},     {4, 4},     {3, 2},      {2, 2},   {1, 1}};
  uint32_t seed = 1;
  for (const auto& [w, h] : sizes) {
    const Image16 image = random_image(w, h, seed++);
    const ImagePyramid pyramid = build_pyramid(image, 4);
    ASSERT_EQ(pyramid.num_levels(), 5);
    EXPECT_EQ(pyramid.level(0), image);
    Image16 expected = image;
    for (int l = 1; l < 5; ++l) {
      EXPECT_EQ(pyramid.level(l).width(), w >> l) << w << "x" << h << " level " << l;
      EXPECT_EQ(pyramid.level(l).height(), h >> l) << w << "x" << h << " level " << l;
      expected = downsample_plain(expected);
      ASSERT_EQ(pyramid.level(l), expected) << w << "x" << h << " level " << l;
    }
  }
}

TEST(ImagePyramid, EuRoCLevelSizesHalveWithFloor) {
  const ImagePyramid pyramid = build_pyramid(Image16(752, 480, 1000), 3);
  EXPECT_EQ(pyramid.level(1).width(), 376);
  EXPECT_EQ(pyramid.level(2).width(), 188);
  EXPECT_EQ(pyramid.level(3).width(), 94);
  EXPECT_EQ(pyramid.level(3).height(), 60);
  for (uint16_t v : pyramid.level(3).pixels()) EXPECT_EQ(v, 1000);  // the kernel sums to 1
}

TEST(ImagePyramid, RoundsHalfUp) {
  // One pixel of 32 at (2, 2) of a 6×6 image (no reflection reaches it): dst(1, 1) = 36·32 / 256
  // = 4.5, which rounds up to 5.
  Image16 image(6, 6, 0);
  image(2, 2) = 32;
  const ImagePyramid pyramid = build_pyramid(image, 1);
  EXPECT_EQ(pyramid.level(1)(1, 1), 5);
}

// cv::pyrDown uses the same kernel, reflect-101 and (sum + 128) >> 8 on 16-bit input.
void expect_same_as_pyr_down(const Image16& image) {
  const ImagePyramid pyramid = build_pyramid(image, 4);
  cv::Mat level(image.height(), image.width(), CV_16UC1, const_cast<uint16_t*>(image.data()));
  for (int l = 1; l <= 4; ++l) {
    cv::Mat next;
    cv::pyrDown(level, next, cv::Size(level.cols / 2, level.rows / 2), cv::BORDER_REFLECT_101);
    const Image16& ours = pyramid.level(l);
    ASSERT_EQ(next.cols, ours.width());
    ASSERT_EQ(next.rows, ours.height());
    int mismatches = 0;
    for (int y = 0; y < next.rows; ++y) {
      for (int x = 0; x < next.cols; ++x) mismatches += next.at<uint16_t>(y, x) != ours(x, y);
    }
    EXPECT_EQ(mismatches, 0) << image.width() << "x" << image.height() << " level " << l;
    level = next;
  }
}

TEST(ImagePyramid, AgreesWithOpenCvPyrDownOnRealFrames) {
  const cv::Mat frame = test::read_grey8(test::list_pngs(test::euroc_cam_dir(0)).at(10));
  expect_same_as_pyr_down(test::to_image16(frame));
  // A 741x375 crop of the other camera: odd sizes at every level (370x187, 185x93, 92x46), where the
  // border rule shows (KITTI's 1242x375 frames, not in the repository, checked that before).
  const cv::Mat other = test::read_grey8(test::list_pngs(test::euroc_cam_dir(1)).at(3));
  expect_same_as_pyr_down(test::to_image16(other(cv::Rect(5, 50, 741, 375)).clone()));
}

}  // namespace
}  // namespace vkvio::frontend::cpu
