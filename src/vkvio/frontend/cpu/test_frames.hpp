// SPDX-License-Identifier: BSD-3-Clause
// Test-only helpers (included by *_test.cpp only): the real EuRoC frames of data/ and the real KITTI
// frames of ../shared,
// read with OpenCV (the oracle library of these tests) and converted as Basalt does (8-bit << 8).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_rigs.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/image.hpp"

namespace vkvio::frontend::cpu::test {

/// Sorted image paths of one camera folder (EuRoC mav0/camN/data or KITTI image_0N/data).
inline std::vector<std::filesystem::path> list_pngs(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".png") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline std::filesystem::path euroc_cam_dir(int cam) {
  return vkvio::test::real_euroc_dir() / "mav0" / ("cam" + std::to_string(cam)) / "data";
}
inline std::filesystem::path kitti_cam_dir(int cam) {
  return vkvio::test::shared_kitti_dir() / ("image_0" + std::to_string(cam)) / "data";
}

inline cv::Mat read_grey8(const std::filesystem::path& path) {
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) ADD_FAILURE() << "cannot read " << path;
  return image;
}

inline Image16 to_image16(const cv::Mat& grey8) {
  Image16 image(grey8.cols, grey8.rows);
  for (int y = 0; y < grey8.rows; ++y) {
    for (int x = 0; x < grey8.cols; ++x) image(x, y) = static_cast<uint16_t>(grey8.at<uint8_t>(y, x) << 8);
  }
  return image;
}

inline Image16 read_image16(const std::filesystem::path& path) { return to_image16(read_grey8(path)); }

/// A view of an 8-bit cv::Mat without copying.
inline ImageView<const uint8_t> view_of(const cv::Mat& grey8) {
  return {grey8.ptr<uint8_t>(0), grey8.cols, grey8.rows, static_cast<std::ptrdiff_t>(grey8.step1())};
}

using vkvio::test::euroc_ds_calibration;
using vkvio::test::kitti_calibration;

/// Frames [0, max_frames) of a two-camera folder pair, as FrameSets.
inline std::vector<FrameSet> load_stereo(const std::filesystem::path& cam0_dir, const std::filesystem::path& cam1_dir,
                                         std::size_t max_frames) {
  const auto left = list_pngs(cam0_dir);
  const auto right = list_pngs(cam1_dir);
  std::vector<FrameSet> frames;
  for (std::size_t i = 0; i < std::min({left.size(), right.size(), max_frames}); ++i) {
    FrameSet set;
    set.t_ns = static_cast<int64_t>(i) * 50'000'000;
    set.frame_index = i;
    set.images.push_back(read_image16(left[i]));
    set.images.push_back(read_image16(right[i]));
    frames.push_back(std::move(set));
  }
  return frames;
}

}  // namespace vkvio::frontend::cpu::test
