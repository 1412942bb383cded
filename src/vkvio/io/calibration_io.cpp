// SPDX-License-Identifier: BSD-3-Clause
// Which calibration reader a path needs.
#include "vkvio/io/calibration_io.hpp"

#include <fstream>
#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/io/kitti_calibration.hpp"
#include "vkvio/io/yaml_field.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

std::string_view calibration_format_name(CalibrationFormat format) {
  switch (format) {
    case CalibrationFormat::BasaltJson: return "basalt-json";
    case CalibrationFormat::Euroc: return "euroc";
    case CalibrationFormat::Kalibr: return "kalibr";
    case CalibrationFormat::Kitti: return "kitti";
  }
  return "unknown";
}

namespace {

char first_non_space_char(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char c = '\0';
  while (in.get(c)) {
    if (!std::isspace(static_cast<unsigned char>(c))) return c;
  }
  return '\0';
}

}  // namespace

CalibrationFormat detect_calibration_format(const fs::path& path) {
  std::error_code ec;
  const std::string file = path.string();
  if (fs::is_directory(path, ec)) {
    if (fs::is_directory(path / "mav0", ec) || fs::is_regular_file(path / "cam0" / "sensor.yaml", ec)) {
      return CalibrationFormat::Euroc;
    }
    if (fs::is_regular_file(path / "calib_cam_to_cam.txt", ec) || fs::is_regular_file(path / "calib.txt", ec)) {
      return CalibrationFormat::Kitti;
    }
    throw make_error(
        "{}: no calibration found in this folder (expected mav0/ or cam0/sensor.yaml of EuRoC, or KITTI's "
        "calib_cam_to_cam.txt / calib.txt)",
        file);
  }
  if (!fs::exists(path, ec)) throw make_error("{}: no such calibration file or folder", file);
  const std::string ext = path.extension().string();
  if (ext == ".json" || first_non_space_char(path) == '{') return CalibrationFormat::BasaltJson;
  if (ext == ".txt") return CalibrationFormat::Kitti;
  if (ext == ".yaml" || ext == ".yml") {
    if (path.filename() == "sensor.yaml") return CalibrationFormat::Euroc;
    return CalibrationFormat::Kalibr;
  }
  throw make_error(
      "{}: unknown calibration format (expected Basalt .json, Kalibr .yaml, KITTI .txt or an EuRoC folder)", file);
}

camera::Calibration load_calibration(const fs::path& path) {
  switch (detect_calibration_format(path)) {
    case CalibrationFormat::BasaltJson: return load_basalt_calibration_json(path);
    case CalibrationFormat::Kalibr: return load_kalibr_calibration(path);
    case CalibrationFormat::Kitti: {
      std::error_code ec;
      if (!fs::is_directory(path, ec)) return load_kitti_calibration(path);
      const fs::path raw = path / "calib_cam_to_cam.txt";
      return load_kitti_calibration(fs::is_regular_file(raw, ec) ? raw : path / "calib.txt");
    }
    case CalibrationFormat::Euroc: {
      std::error_code ec;
      // A camN/sensor.yaml stands for its dataset: mav0 is two levels up.
      if (fs::is_regular_file(path, ec)) return load_euroc_calibration(path.parent_path().parent_path());
      return load_euroc_calibration(path);
    }
  }
  return {};
}

}  // namespace vkvio::io
