// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/kitti_calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/png_io.hpp"
#include "vkvio/io/text_table.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

/// "KEY: v0 v1 …" lines; values that are not numbers (calib_time: 09-Jan-2012 …) stay unparsed.
struct KeyedValues {
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::size_t> line_numbers;
};

KeyedValues read_keyed_values(const fs::path& path) {
  KeyedValues out;
  for_each_line(path, ' ', [&](const TextLine& line) {
    std::string key(line.fields[0]);
    if (key.empty() || key.back() != ':') {
      line.fail("expected 'KEY: value …'");
    }
    key.pop_back();
    std::vector<double> numbers;
    bool numeric = true;
    for (std::size_t i = 1; i < line.fields.size() && numeric; ++i) {
      try {
        numbers.push_back(line.as_double(i));
      } catch (const Error&) {
        numeric = false;
      }
    }
    if (numeric) {
      out.values[key] = std::move(numbers);
      out.line_numbers[key] = line.line_number;
    }
  });
  return out;
}

const std::vector<double>& require(const KeyedValues& kv, const fs::path& path, const std::string& key,
                                   std::size_t count) {
  const auto it = kv.values.find(key);
  if (it == kv.values.end()) throw make_error("{}: key {} not found (or not numeric)", path.string(), key);
  if (it->second.size() != count) {
    throw make_error("{}:{}: {} has {} numbers, expected {}", path.string(), kv.line_numbers.at(key), key,
                     it->second.size(), count);
  }
  return it->second;
}

struct RectifiedCamera {
  camera::CameraModel<double> model;
  Eigen::Vector3d t_cam_cam0;  ///< cam0's origin in this camera's frame
};

RectifiedCamera from_projection(const std::vector<double>& P, const fs::path& path, const std::string& key) {
  const double fx = P[0], cx = P[2], fy = P[5], cy = P[6];
  if (!(fx > 0.0) || !(fy > 0.0) || P[1] != 0.0 || P[4] != 0.0 || P[8] != 0.0 || P[9] != 0.0 || P[10] != 1.0) {
    throw make_error("{}: {} is not a rectified projection K·[I|t] with fx, fy > 0 (got fx {} fy {})", path.string(),
                     key, fx, fy);
  }
  Eigen::Vector4d params(fx, fy, cx, cy);
  const double tz = P[11];
  return {camera::CameraModel<double>(camera::CameraType::Pinhole, params),
          Eigen::Vector3d((P[3] - cx * tz) / fx, (P[7] - cy * tz) / fy, tz)};
}

Eigen::Vector2i size_from_first_png(const fs::path& folder) {
  if (!is_directory_noexcept(folder)) return Eigen::Vector2i::Zero();
  std::vector<fs::path> pngs;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.path().extension() == ".png") pngs.push_back(entry.path());
  }
  if (pngs.empty()) return Eigen::Vector2i::Zero();
  const PngSize size = read_png_size(*std::min_element(pngs.begin(), pngs.end()));
  return {size.width, size.height};
}

}  // namespace

camera::Calibration load_kitti_calibration(const fs::path& path) {
  const KeyedValues kv = read_keyed_values(path);
  const bool raw = kv.values.count("P_rect_00") > 0;
  const bool odometry = kv.values.count("P0") > 0;
  if (!raw && !odometry) {
    throw make_error(
        "{}: neither P_rect_00 (KITTI raw calib_cam_to_cam.txt) nor P0 (KITTI odometry calib.txt) "
        "found",
        path.string());
  }
  const std::string key0 = raw ? "P_rect_00" : "P0";
  const std::string key1 = raw ? "P_rect_01" : "P1";
  const RectifiedCamera cam0 = from_projection(require(kv, path, key0, 12), path, key0);
  const RectifiedCamera cam1 = from_projection(require(kv, path, key1, 12), path, key1);
  if (cam0.t_cam_cam0.norm() > 1e-9) {
    throw make_error("{}: {} has a non-zero translation column; expected the reference camera", path.string(), key0);
  }

  camera::Calibration calibration;
  calibration.cameras = {cam0.model, cam1.model};
  // Rectified cameras share the orientation of cam0; only the baseline separates them.
  calibration.T_imu_cam = {SE3d(), SE3d(SO3d(), -cam1.t_cam_cam0)};
  if (raw) {
    for (const char* key : {"S_rect_00", "S_rect_01"}) {
      const std::vector<double>& size = require(kv, path, key, 2);
      calibration.resolution.emplace_back(static_cast<int>(std::lround(size[0])),
                                          static_cast<int>(std::lround(size[1])));
    }
  } else {
    const fs::path folder = path.parent_path();
    calibration.resolution = {size_from_first_png(folder / "image_0"), size_from_first_png(folder / "image_1")};
  }
  return calibration;
}

}  // namespace vkvio::io
