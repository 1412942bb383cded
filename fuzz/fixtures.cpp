// SPDX-License-Identifier: BSD-3-Clause
#include "fixtures.hpp"

#include <fmt/format.h>

#include "fuzz_target.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::fuzz {
namespace fs = std::filesystem;

std::string_view asl_frames_csv() {
  return "#timestamp [ns],filename\n"
         "1403715273262142976,1403715273262142976.png\n"
         "1403715273312143104,1403715273312143104.png\n"
         "1403715273362142976,1403715273362142976.png\n";
}

std::string_view asl_imu_csv() {
  return "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
         "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
         "1403715273252143104,-0.0020943951023931952,0.017453292519943295,0.07749261878854824,9.0874956,"
         "0.0,-3.2690866\n"
         "1403715273277143040,-0.0027925268031909274,0.01605702911834783,0.07888888092812241,9.1119523,"
         "0.0408614,-3.3995225\n"
         "1403715273302142976,-0.0013962634015954637,0.015358897417550098,0.07958701262892015,9.0793225,"
         "0.0,-3.4076948\n"
         "1403715273327143168,-0.0027925268031909274,0.014660765716752369,0.07749261878854824,9.1201249,"
         "0.0408614,-3.3913498\n"
         "1403715273352142848,-0.0013962634015954637,0.013264502315156905,0.07609635538695277,9.0792834,"
         "0.0,-3.3422752\n"
         "1403715273377142784,-0.0020943951023931952,0.015358897417550098,0.07539822368615503,9.1201249,"
         "0.0,-3.4486132\n";
}

std::string_view asl_ground_truth_csv() {
  return "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n"
         "1403715273262142976,0.878612,2.142470,0.947262,0.060514,-0.828459,-0.058956,-0.553641\n"
         "1403715273312143104,0.878597,2.142470,0.947264,0.060501,-0.828458,-0.058965,-0.553642\n"
         "1403715273362142976,0.878583,2.142470,0.947265,0.060488,-0.828457,-0.058973,-0.553643\n";
}

std::string_view euroc_camera_yaml() {
  return "%YAML:1.0\n"
         "sensor_type: camera\n"
         "T_BS:\n"
         "  cols: 4\n"
         "  rows: 4\n"
         "  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n"
         "         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
         "        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n"
         "         0.0, 0.0, 0.0, 1.0]\n"
         "rate_hz: 20\n"
         "resolution: [752, 480]\n"
         "camera_model: pinhole\n"
         "intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
         "distortion_model: radial-tangential\n"
         "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n";
}

std::string_view euroc_imu_yaml() {
  return "%YAML:1.0\n"
         "sensor_type: imu\n"
         "T_BS:\n"
         "  cols: 4\n"
         "  rows: 4\n"
         "  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n"
         "rate_hz: 200\n"
         "gyroscope_noise_density: 1.6968e-04\n"
         "gyroscope_random_walk: 1.9393e-05\n"
         "accelerometer_noise_density: 2.0000e-3\n"
         "accelerometer_random_walk: 3.0000e-3\n";
}

std::string_view kalibr_camchain_yaml() {
  return "cam0:\n"
         "  T_cam_imu:\n"
         "  - [0.0, -1.0, 0.0, 0.1]\n"
         "  - [1.0, 0.0, 0.0, 0.2]\n"
         "  - [0.0, 0.0, 1.0, 0.3]\n"
         "  - [0.0, 0.0, 0.0, 1.0]\n"
         "  camera_model: pinhole\n"
         "  distortion_coeffs: [-0.28, 0.07, 0.0002, 0.00002]\n"
         "  distortion_model: radtan\n"
         "  intrinsics: [458.6, 457.3, 367.2, 248.4]\n"
         "  resolution: [752, 480]\n"
         "cam1:\n"
         "  T_cam_imu: [[1, 0, 0, -0.11], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
         "  camera_model: ds\n"
         "  distortion_model: none\n"
         "  intrinsics: [-0.24, 0.57, 349.8, 348.7, 365.9, 249.3]\n"
         "  resolution: [752, 480]\n";
}

std::string_view kalibr_imu_yaml() {
  return "imu0:\n"
         "  accelerometer_noise_density: 0.0028\n"
         "  accelerometer_random_walk: 0.00086\n"
         "  gyroscope_noise_density: 0.00016\n"
         "  gyroscope_random_walk: 2.2e-05\n"
         "  update_rate: 400.0\n";
}

void write_asl_fixture(const fs::path& root) {
  const fs::path mav0 = root / "mav0";
  Image8 image(16, 12);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 16; ++x) image(x, y) = static_cast<uint8_t>(x * 13 + y * 7);
  for (const char* cam : {"cam0", "cam1"}) {
    fs::create_directories(mav0 / cam / "data");
    write_text(mav0 / cam / "data.csv", asl_frames_csv());
    for (const char* t : {"1403715273262142976", "1403715273312143104", "1403715273362142976"}) {
      io::write_png(mav0 / cam / "data" / fmt::format("{}.png", t), image);
    }
  }
  write_text(mav0 / "imu0" / "data.csv", asl_imu_csv());
  write_text(mav0 / "state_groundtruth_estimate0" / "data.csv", asl_ground_truth_csv());
}

void exercise_calibration(const camera::Calibration& calibration, const fs::path& scratch) {
  for (const auto& camera : calibration.cameras) {
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, -0.2, 1),
                                     Eigen::Vector3d(1, 1, 0.1), Eigen::Vector3d(-2, 0.5, -1)}) {
      Eigen::Vector2d px;
      if (camera.project(p, px)) {
        Eigen::Vector3d bearing;
        (void)camera.unproject(px, bearing);
      }
    }
  }
  // What the writer writes, the reader must read: a calibration accepted once is never lost.
  const fs::path json = scratch / "roundtrip_calib.json";
  try {
    io::save_calibration_json(calibration, json);
  } catch (const vkvio::Error&) {
    return;  // refusing to write (e.g. an unknown image size) is a clean answer
  }
  try {
    (void)io::load_basalt_calibration_json(json);
  } catch (const vkvio::Error& error) {
    throw ContractViolation(
        fmt::format("an accepted calibration does not read back from Basalt JSON: {}", error.what()));
  }
}

}  // namespace vkvio::fuzz

#include "vkvio/io/asl_dataset_reader.hpp"
#include "vkvio/io/dataset_checks.hpp"
#include "vkvio/io/dataset_summary.hpp"

namespace vkvio::fuzz {

void fuzz_asl_file(std::string_view target, const fs::path& relative_file, std::span<const uint8_t> data) {
  const fs::path root = scratch_dir(target);
  if (!fs::exists(root / "mav0")) write_asl_fixture(root);
  write_bytes(root / "mav0" / relative_file, data);
  expect_clean_errors([&] {
    const io::AslDatasetReader reader(root, io::DatasetFormat::Auto);
    (void)io::format_dataset_summary(io::summarize_dataset(reader));
    io::check_all_image_sizes(reader);
    (void)reader.load_frame(0);
  });
}

}  // namespace vkvio::fuzz
