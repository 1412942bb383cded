// SPDX-License-Identifier: BSD-3-Clause
// Basalt's calibration JSON: cereal's layout, everything under "value0".
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/checked_file.hpp"
#include "vkvio/io/output_folder.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string json_type_name(const json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return fmt::format("the string \"{}\"", j.get<std::string>());
  if (j.is_array()) return fmt::format("an array of {}", j.size());
  if (j.is_object()) return "an object";
  if (j.is_boolean()) return "a boolean";
  return "null";
}

/// One JSON value and where it sits ("value0.intrinsics[1]"), so every error names file and field.
class Field {
 public:
  Field(const json& value, std::string where, const std::string& file)
      : value_(value), where_(std::move(where)), file_(file) {}

  [[nodiscard]] bool has(const std::string& key) const { return value_.is_object() && value_.contains(key); }
  [[nodiscard]] const std::string& where() const { return where_; }
  [[nodiscard]] const json& value() const { return value_; }

  [[nodiscard]] Field operator[](const std::string& key) const {
    if (!value_.is_object())
      fail(fmt::format("is {} (expected an object with field \"{}\")", json_type_name(value_), key));
    const auto it = value_.find(key);
    if (it == value_.end()) throw make_error("{}: missing field {}.{}", file_, where_, key);
    return Field(*it, where_ + "." + key, file_);
  }
  [[nodiscard]] Field operator[](std::size_t index) const {
    return Field(value_.at(index), fmt::format("{}[{}]", where_, index), file_);
  }

  /// An array; `expected_size` 0 accepts any size.
  std::size_t array_size(std::size_t expected_size = 0) const {
    if (!value_.is_array()) fail(fmt::format("is {} (expected an array)", json_type_name(value_)));
    if (expected_size != 0 && value_.size() != expected_size) {
      fail(fmt::format("has {} entries (expected {})", value_.size(), expected_size));
    }
    return value_.size();
  }

  [[nodiscard]] double number() const {
    if (!value_.is_number()) fail(fmt::format("is {} (expected a number)", json_type_name(value_)));
    const double v = value_.get<double>();
    if (!std::isfinite(v)) fail("is not finite");
    return v;
  }
  [[nodiscard]] int64_t integer() const {
    if (!value_.is_number_integer()) fail(fmt::format("is {} (expected an integer)", json_type_name(value_)));
    return value_.get<int64_t>();
  }
  [[nodiscard]] std::string string() const {
    if (!value_.is_string()) fail(fmt::format("is {} (expected a string)", json_type_name(value_)));
    return value_.get<std::string>();
  }

  template <int N>
  [[nodiscard]] Eigen::Matrix<double, N, 1> vector() const {
    array_size(N);
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = (*this)[static_cast<std::size_t>(i)].number();
    return v;
  }

  [[noreturn]] void fail(const std::string& what) const { throw make_error("{}: {} {}", file_, where_, what); }

 private:
  const json& value_;
  std::string where_;
  const std::string& file_;
};

SE3d read_pose(const Field& f) {
  const Eigen::Vector3d t(f["px"].number(), f["py"].number(), f["pz"].number());
  const Eigen::Quaterniond q(f["qw"].number(), f["qx"].number(), f["qy"].number(), f["qz"].number());
  const double norm = q.coeffs().norm();
  // Files are written with ~16 digits; 1e-6 tolerates float-precision writers, not a wrong layout.
  if (std::abs(norm - 1.0) > 1e-6) {
    f.fail(fmt::format("quaternion (qx qy qz qw) = ({} {} {} {}) is not unit length (norm {})", q.x(), q.y(), q.z(),
                       q.w(), norm));
  }
  return SE3d(q, t);
}

/// A noise density is a 3-vector in Basalt's files; older files have one number for all axes.
Eigen::Vector3d read_vec3_or_scalar(const Field& f) {
  if (f.value().is_number()) return Eigen::Vector3d::Constant(f.number());
  return f.vector<3>();
}

camera::CameraModel<double> read_camera(const Field& f) {
  const Field type_field = f["camera_type"];
  const std::string type_name = type_field.string();
  camera::CameraType type;
  try {
    type = camera::camera_type_from_name(type_name);
  } catch (const Error& e) {
    // camera_type_from_name says 'camera_type "x" is not supported (…)'; put the field path in front.
    type_field.fail(fmt::format("= \"{}\" is not supported{}", type_name,
                                std::string(e.what()).substr(std::string(e.what()).find(" (expected"))));
  }
  const Field params_field = f["intrinsics"];
  const auto& names = camera::param_names(type);
  Eigen::VectorXd params(static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) params[static_cast<Eigen::Index>(i)] = params_field[names[i]].number();
  double rpmax = 0.0;
  if (type == camera::CameraType::PinholeRadtan8)
    rpmax = params_field.has("rpmax") ? params_field["rpmax"].number() : -1.0;
  if (!(params[0] > 0.0) || !(params[1] > 0.0)) {
    params_field.fail(fmt::format("has fx = {}, fy = {} (expected both > 0)", params[0], params[1]));
  }
  return camera::CameraModel<double>(type, params, rpmax);
}

}  // namespace

camera::Calibration load_basalt_calibration_json(const fs::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw make_error("{}: cannot open calibration file ({})", file, fs::exists(path) ? "not readable" : "no such file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    throw make_error("{}: not valid JSON (byte {}): {}", file, e.byte, e.what());
  } catch (const json::exception& e) {  // e.g. out_of_range 406: a number beyond double's range
    throw make_error("{}: not valid JSON: {}", file, e.what());
  }
  if (!doc.is_object() || !doc.contains("value0")) {
    throw make_error("{}: missing field value0 (expected Basalt's calibration layout {{\"value0\": {{...}}}})", file);
  }
  if (doc["value0"].is_object() && !doc["value0"].contains("T_imu_cam") && !doc["value0"].contains("intrinsics")) {
    for (const auto& [key, value] : doc["value0"].items()) {
      if (key.rfind("config.", 0) != 0) continue;
      // A config given as --calib would fail on its first missing field; say what it is instead.
      throw make_error(
          "{}: this is a config (value0.\"{}\", ...), not a calibration (value0.T_imu_cam, "
          "value0.intrinsics): give it as --config",
          file, key);
    }
  }
  const Field root(doc["value0"], "value0", file);

  camera::Calibration calib;
  const Field poses = root["T_imu_cam"];
  const Field intrinsics = root["intrinsics"];
  const Field resolution = root["resolution"];
  const std::size_t num_cams = intrinsics.array_size();
  if (num_cams == 0) intrinsics.fail("is empty (expected one entry per camera)");
  if (poses.array_size() != num_cams) {
    poses.fail(fmt::format("has {} entries but value0.intrinsics has {} (expected one per camera)", poses.array_size(),
                           num_cams));
  }
  if (resolution.array_size() != num_cams) {
    resolution.fail(fmt::format("has {} entries but value0.intrinsics has {} (expected one per camera)",
                                resolution.array_size(), num_cams));
  }
  for (std::size_t i = 0; i < num_cams; ++i) {
    calib.T_imu_cam.push_back(read_pose(poses[i]));
    calib.cameras.push_back(read_camera(intrinsics[i]));
    const Field res = resolution[i];
    res.array_size(2);
    const int64_t w = res[0].integer(), h = res[1].integer();
    if (w <= 0 || h <= 0 || w > 65535 || h > 65535) res.fail(fmt::format("= [{}, {}] is not a valid image size", w, h));
    calib.resolution.emplace_back(static_cast<int>(w), static_cast<int>(h));
  }

  auto& imu = calib.imu;
  if (root.has("calib_accel_bias")) imu.calib_accel_bias = root["calib_accel_bias"].vector<9>();
  if (root.has("calib_gyro_bias")) imu.calib_gyro_bias = root["calib_gyro_bias"].vector<12>();
  if (root.has("imu_update_rate")) imu.imu_update_rate_hz = root["imu_update_rate"].number();
  if (root.has("accel_noise_std")) imu.accel_noise_std = read_vec3_or_scalar(root["accel_noise_std"]);
  if (root.has("gyro_noise_std")) imu.gyro_noise_std = read_vec3_or_scalar(root["gyro_noise_std"]);
  if (root.has("accel_bias_std")) imu.accel_bias_std = read_vec3_or_scalar(root["accel_bias_std"]);
  if (root.has("gyro_bias_std")) imu.gyro_bias_std = read_vec3_or_scalar(root["gyro_bias_std"]);
  if (root.has("cam_time_offset_ns")) calib.cam_time_offset_ns = root["cam_time_offset_ns"].integer();
  return calib;
}

namespace {

nlohmann::ordered_json pose_json(const SE3d& T) {
  const Eigen::Quaterniond& q = T.unit_quaternion();
  const Eigen::Vector3d& t = T.translation();
  return {{"px", t.x()}, {"py", t.y()}, {"pz", t.z()}, {"qx", q.x()}, {"qy", q.y()}, {"qz", q.z()}, {"qw", q.w()}};
}

template <int N>
nlohmann::ordered_json vector_json(const Eigen::Matrix<double, N, 1>& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (int i = 0; i < N; ++i) out.push_back(v[i]);
  return out;
}

}  // namespace

void save_calibration_json(const camera::Calibration& calib, const fs::path& path) {
  const std::size_t n = calib.num_cameras();
  VKVIO_ENSURE(calib.T_imu_cam.size() == n && calib.resolution.size() == n,
               "calibration has {} cameras, {} poses, {} resolutions", n, calib.T_imu_cam.size(),
               calib.resolution.size());
  for (std::size_t i = 0; i < n; ++i) {
    // 0x0 is the in-memory "unknown" (e.g. a KITTI calib.txt without images beside it); Basalt's
    // layout needs a real size, and a file we could not read back must not be written.
    if (calib.resolution[i].x() <= 0 || calib.resolution[i].y() <= 0) {
      throw make_error("{}: camera {} has no known image size ({}x{}); Basalt's calibration JSON needs one",
                       path.string(), i, calib.resolution[i].x(), calib.resolution[i].y());
    }
  }
  using ojson = nlohmann::ordered_json;
  ojson poses = ojson::array(), intrinsics = ojson::array(), resolution = ojson::array(), vignette = ojson::array();
  for (std::size_t i = 0; i < n; ++i) {
    poses.push_back(pose_json(calib.T_imu_cam[i]));
    const auto& cam = calib.cameras[i];
    ojson params = ojson::object();
    const auto& names = camera::param_names(cam.type());
    for (std::size_t k = 0; k < names.size(); ++k) params[names[k]] = cam.params()[static_cast<Eigen::Index>(k)];
    if (cam.type() == camera::CameraType::PinholeRadtan8) params["rpmax"] = cam.rpmax();
    intrinsics.push_back({{"camera_type", std::string(camera::camera_type_name(cam.type()))}, {"intrinsics", params}});
    resolution.push_back({calib.resolution[i].x(), calib.resolution[i].y()});
  }
  const auto& imu = calib.imu;
  const SE3d identity;
  // Basalt's loader also reads vignette and the mocap fields: write neutral values so it accepts the file.
  ojson value0 = {{"T_imu_cam", poses},
                  {"intrinsics", intrinsics},
                  {"resolution", resolution},
                  {"vignette", vignette},
                  {"calib_accel_bias", vector_json<9>(imu.calib_accel_bias)},
                  {"calib_gyro_bias", vector_json<12>(imu.calib_gyro_bias)},
                  {"imu_update_rate", imu.imu_update_rate_hz},
                  {"accel_noise_std", vector_json<3>(imu.accel_noise_std)},
                  {"gyro_noise_std", vector_json<3>(imu.gyro_noise_std)},
                  {"accel_bias_std", vector_json<3>(imu.accel_bias_std)},
                  {"gyro_bias_std", vector_json<3>(imu.gyro_bias_std)},
                  {"T_mocap_world", pose_json(identity)},
                  {"T_imu_marker", pose_json(identity)},
                  {"mocap_time_offset_ns", 0},
                  {"mocap_to_imu_offset_ns", 0},
                  {"cam_time_offset_ns", calib.cam_time_offset_ns}};
  const ojson doc = {{"value0", value0}};
  // Through a hidden temporary, every write checked, renamed into place: a failed write never
  // leaves half a calibration behind, nor the temporary.
  const fs::path tmp = temporary_path_of(path);
  try {
    write_file_checked(tmp, doc.dump(4) + '\n');
  } catch (const Error&) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw make_error("{}: cannot rename {} into place: {}", path.string(), tmp.string(), ec.message());
  }
}

}  // namespace vkvio::io
