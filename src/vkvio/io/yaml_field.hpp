// SPDX-License-Identifier: BSD-3-Clause
// Internal to io/: a yaml-cpp node that knows its file and its path ("cam0.T_cam_imu[2]"), so every
// error of the EuRoC and Kalibr calibration readers names both.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/core/se3.hpp"

namespace vkvio::io::detail {

class YamlField {
 public:
  YamlField(YAML::Node node, std::string where, std::string file)
      : node_(std::move(node)), where_(std::move(where)), file_(std::move(file)) {}

  /// Parses `path`, tolerating OpenCV's "%YAML:1.0" first line (EuRoC's sensor.yaml files).
  static YamlField load(const std::filesystem::path& path);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] YamlField operator[](const std::string& key) const;  ///< throws "missing field"
  [[nodiscard]] YamlField operator[](std::size_t index) const;
  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] const std::string& where() const { return where_; }
  [[nodiscard]] const std::string& file() const { return file_; }

  std::size_t sequence_size(std::size_t expected = 0) const;
  [[nodiscard]] double number() const;
  [[nodiscard]] std::string string() const;
  [[nodiscard]] std::vector<double> numbers(std::size_t expected = 0) const;
  /// A 4×4 homogeneous transform, as a flat 16-sequence, 4 rows of 4, or OpenCV's {rows, cols, data}.
  /// The rotation must be orthonormal to 1e-4 (a calibration printed with 5+ digits); the returned
  /// rotation is re-orthonormalised, and the last row must be 0 0 0 1.
  [[nodiscard]] SE3d transform() const;

  [[noreturn]] void fail(const std::string& what) const;

 private:
  YAML::Node node_;
  std::string where_;
  std::string file_;
};

}  // namespace vkvio::io::detail
