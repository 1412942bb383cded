// SPDX-License-Identifier: BSD-3-Clause
// Tiny datasets written by the io tests themselves (a few 16×12 PNGs and short CSV files), so each
// bad-input case can be made by changing one file.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::io::test_fixtures {

namespace fs = std::filesystem;

inline constexpr int64_t kFirstFrameNs = 1'000'000'000'000;
inline constexpr int64_t kFramePeriodNs = 50'000'000;  // 20 Hz
inline constexpr int64_t kImuPeriodNs = 5'000'000;     // 200 Hz

inline void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// Pixel value encodes frame and camera so tests can tell images apart.
inline Image8 fixture_image(int width, int height, std::size_t frame, std::size_t cam) {
  Image8 image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      image(x, y) = static_cast<uint8_t>(frame * 16 + cam * 4 + static_cast<std::size_t>(x + y) % 4);
  return image;
}

struct AslSpec {
  std::size_t num_frames = 5;
  std::size_t num_cameras = 2;
  int width = 16;
  int height = 12;
  bool imu = true;
  const char* ground_truth_folder = "state_groundtruth_estimate0";  ///< nullptr: none
};

inline int64_t frame_t_ns(std::size_t frame) { return kFirstFrameNs + static_cast<int64_t>(frame) * kFramePeriodNs; }

/// Writes root/mav0/{camK/data/*.png, camK/data.csv, imu0/data.csv, <gt>/data.csv}.
inline void write_asl_dataset(const fs::path& root, const AslSpec& spec = {}) {
  const fs::path mav0 = root / "mav0";
  std::string frame_list = "#timestamp [ns],filename\n";
  for (std::size_t frame = 0; frame < spec.num_frames; ++frame) {
    frame_list += fmt::format("{},{}.png\n", frame_t_ns(frame), frame_t_ns(frame));
  }
  for (std::size_t cam = 0; cam < spec.num_cameras; ++cam) {
    const fs::path dir = mav0 / fmt::format("cam{}", cam);
    fs::create_directories(dir / "data");
    write_text(dir / "data.csv", frame_list);
    for (std::size_t frame = 0; frame < spec.num_frames; ++frame) {
      write_png(dir / "data" / fmt::format("{}.png", frame_t_ns(frame)),
                fixture_image(spec.width, spec.height, frame, cam));
    }
  }
  const int64_t last_ns = frame_t_ns(spec.num_frames - 1);
  if (spec.imu) {
    std::string imu =
        "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
        "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
    for (int64_t t = kFirstFrameNs; t <= last_ns; t += kImuPeriodNs) imu += fmt::format("{},0.1,0.2,0.3,0,0,9.81\n", t);
    write_text(mav0 / "imu0" / "data.csv", imu);
  }
  if (spec.ground_truth_folder != nullptr) {
    std::string gt = "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n";
    for (std::size_t frame = 0; frame < spec.num_frames; ++frame) {
      gt += fmt::format("{},{},0,0,1,0,0,0\n", frame_t_ns(frame), 0.1 * static_cast<double>(frame));
    }
    write_text(mav0 / spec.ground_truth_folder / "data.csv", gt);
  }
}

/// Cameras 00 and 01 of KITTI raw 2011_09_26's calib_cam_to_cam.txt (the rig of drive 0001), every
/// line as the real file writes it (cameras 02 and 03 left out): the real KITTI frames stay in
/// ../shared (CC BY-NC-SA), so the reader's tests write the layout themselves.
inline constexpr const char* kKitti0926CamToCam =
    "calib_time: 09-Jan-2012 13:57:47\n"
    "corner_dist: 9.950000e-02\n"
    "S_00: 1.392000e+03 5.120000e+02\n"
    "K_00: 9.842439e+02 0.000000e+00 6.900000e+02 0.000000e+00 9.808141e+02 2.331966e+02 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "D_00: -3.728755e-01 2.037299e-01 2.219027e-03 1.383707e-03 -7.233722e-02\n"
    "R_00: 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "T_00: 2.573699e-16 -1.059758e-16 1.614870e-16\n"
    "S_rect_00: 1.242000e+03 3.750000e+02\n"
    "R_rect_00: 9.999239e-01 9.837760e-03 -7.445048e-03 -9.869795e-03 9.999421e-01 -4.278459e-03 7.402527e-03 "
    "4.351614e-03 9.999631e-01\n"
    "P_rect_00: 7.215377e+02 0.000000e+00 6.095593e+02 0.000000e+00 0.000000e+00 7.215377e+02 1.728540e+02 "
    "0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "S_01: 1.392000e+03 5.120000e+02\n"
    "K_01: 9.895267e+02 0.000000e+00 7.020000e+02 0.000000e+00 9.878386e+02 2.455590e+02 0.000000e+00 0.000000e+00 "
    "1.000000e+00\n"
    "D_01: -3.644661e-01 1.790019e-01 1.148107e-03 -6.298563e-04 -5.314062e-02\n"
    "R_01: 9.993513e-01 1.860866e-02 -3.083487e-02 -1.887662e-02 9.997863e-01 -8.421873e-03 3.067156e-02 "
    "8.998467e-03 9.994890e-01\n"
    "T_01: -5.370000e-01 4.822061e-03 -1.252488e-02\n"
    "S_rect_01: 1.242000e+03 3.750000e+02\n"
    "R_rect_01: 9.996878e-01 -8.976826e-03 2.331651e-02 8.876121e-03 9.999508e-01 4.418952e-03 -2.335503e-02 "
    "-4.210612e-03 9.997184e-01\n"
    "P_rect_01: 7.215377e+02 0.000000e+00 6.095593e+02 -3.875744e+02 0.000000e+00 7.215377e+02 1.728540e+02 "
    "0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n";

/// The first 6 lines of drive 0001's image_00/timestamps.txt and image_01/timestamps.txt (local
/// clock time as written), and image_00's times in ns as ../shared's times_ns_derived.csv gives them.
inline constexpr std::array<const char*, 6> kKitti0001Times00 = {
    "2011-09-26 13:02:25.967790592", "2011-09-26 13:02:26.070920448", "2011-09-26 13:02:26.174361088",
    "2011-09-26 13:02:26.277073920", "2011-09-26 13:02:26.380190208", "2011-09-26 13:02:26.483196928"};
inline constexpr std::array<const char*, 6> kKitti0001Times01 = {
    "2011-09-26 13:02:25.967791872", "2011-09-26 13:02:26.070921728", "2011-09-26 13:02:26.175269120",
    "2011-09-26 13:02:26.277057024", "2011-09-26 13:02:26.380189696", "2011-09-26 13:02:26.483196416"};
inline constexpr std::array<int64_t, 6> kKitti0001Times00Ns = {1317042145967790592, 1317042146070920448,
                                                               1317042146174361088, 1317042146277073920,
                                                               1317042146380190208, 1317042146483196928};

/// A KITTI raw drive folder as drive 0001 lays it out: calib_cam_to_cam.txt (kKitti0926CamToCam),
/// image_0X/timestamps.txt (the real first 6 lines) and image_0X/data/000000000N.png, 6 synthetic
/// 1242x375 images a camera (fixture_image: the real pixels are what ../shared keeps back).
inline void write_kitti_drive_0001_layout(const fs::path& root) {
  write_text(root / "calib_cam_to_cam.txt", kKitti0926CamToCam);
  for (std::size_t cam = 0; cam < 2; ++cam) {
    const fs::path dir = root / fmt::format("image_0{}", cam);
    std::string times;
    for (const char* line : cam == 0 ? kKitti0001Times00 : kKitti0001Times01) times += std::string(line) + "\n";
    write_text(dir / "timestamps.txt", times);
    fs::create_directories(dir / "data");
    for (std::size_t frame = 0; frame < kKitti0001Times00.size(); ++frame) {
      write_png(dir / "data" / fmt::format("{:010}.png", frame), fixture_image(1242, 375, frame, cam));
    }
  }
}

/// The message of the vkvio::Error that `call` throws, or "(no error)" (test_text.hpp's error_of,
/// under the name the io tests use).
inline std::string error_text(const std::function<void()>& call) { return vkvio::test::error_of(call); }

/// Passes when `text` contains `needle`; the failure message shows both.
inline ::testing::AssertionResult text_contains(const std::string& text, const std::string& needle) {
  if (text.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << needle << "'";
}

}  // namespace vkvio::io::test_fixtures

#define EXPECT_CONTAINS(text, needle) EXPECT_TRUE(::vkvio::io::test_fixtures::text_contains((text), (needle)))
