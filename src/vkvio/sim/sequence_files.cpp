// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/sequence_files.hpp"

#include <fmt/format.h>

#include <charconv>
#include <nlohmann/json.hpp>

#include "vkvio/core/error.hpp"
#include "vkvio/core/text_lines.hpp"
#include "vkvio/core/version.hpp"
#include "vkvio/io/checked_file.hpp"

namespace vkvio::sim {
namespace {

namespace fs = std::filesystem;

/// A file of the sequence; every write checked (a full disk is an error naming the file).
class OutFile {
 public:
  explicit OutFile(const fs::path& path) : out_((fs::create_directories(path.parent_path()), path)) {}
  void write(const std::string& s) { out_.write(s); }
  void close() { out_.close(); }

 private:
  io::CheckedFile out_;
};

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

fs::path camera_image_path(const fs::path& out_dir, std::size_t camera, int64_t t_ns) {
  const fs::path dir = out_dir / "mav0" / fmt::format("cam{}", camera) / "data";
  fs::create_directories(dir);
  return dir / fmt::format("{}.png", t_ns);
}

std::vector<ImuSample> read_imu_csv(const fs::path& path) {
  std::vector<ImuSample> samples;
  for (const NumberedLine& line : read_content_lines(path, "an IMU CSV (t_ns, w xyz, a xyz)")) {
    const std::vector<std::string_view> cells = split_commas(line.text);
    if (cells.size() < 7) {
      throw make_error("{}:{}: has {} fields, expected 7 (t_ns, w xyz, a xyz)", path.string(), line.number,
                       cells.size());
    }
    ImuSample s;
    const auto [end, ec] = std::from_chars(cells[0].data(), cells[0].data() + cells[0].size(), s.t_ns);
    if (ec != std::errc() || end != cells[0].data() + cells[0].size()) {
      if (samples.empty() && line.number == 1) continue;  // a header line without '#'
      throw make_error("{}:{}: timestamp '{}' is not an integer (ns)", path.string(), line.number, cells[0]);
    }
    double v[6];
    for (int k = 0; k < 6; ++k) {
      const std::string cell(cells[static_cast<std::size_t>(k + 1)]);
      char* stop = nullptr;
      v[k] = std::strtod(cell.c_str(), &stop);
      if (cell.empty() || stop != cell.c_str() + cell.size() || !std::isfinite(v[k])) {
        throw make_error("{}:{}: field {} = '{}' is not a finite number", path.string(), line.number, k + 2, cell);
      }
    }
    if (!samples.empty() && s.t_ns <= samples.back().t_ns) {
      throw make_error("{}:{}: timestamp {} is not after the previous one", path.string(), line.number, s.t_ns);
    }
    s.gyro_rad_s = {v[0], v[1], v[2]};
    s.accel_m_s2 = {v[3], v[4], v[5]};
    samples.push_back(s);
  }
  return samples;
}

void write_camera_csv(const fs::path& out_dir, std::size_t camera, const std::vector<int64_t>& stamps_ns) {
  OutFile f(out_dir / "mav0" / fmt::format("cam{}", camera) / "data.csv");
  std::string s = "#timestamp [ns],filename\n";
  for (int64_t t : stamps_ns) s += fmt::format("{},{}.png\n", t, t);
  f.write(s);
  f.close();
  fs::create_directories(out_dir / "mav0" / fmt::format("cam{}", camera) / "data");
}

void write_imu_csv(const fs::path& out_dir, const std::vector<ImuSample>& samples) {
  OutFile f(out_dir / "mav0" / "imu0" / "data.csv");
  std::string s =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
      "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  for (const ImuSample& x : samples) {
    s += fmt::format("{},{},{},{},{},{},{}\n", x.t_ns, x.gyro_rad_s.x(), x.gyro_rad_s.y(), x.gyro_rad_s.z(),
                     x.accel_m_s2.x(), x.accel_m_s2.y(), x.accel_m_s2.z());
  }
  f.write(s);
  f.close();
}

void write_ground_truth_csv(const fs::path& out_dir, const PoseSpline& spline, const SynthesisedImu& imu, bool real_imu,
                            int64_t begin_ns, int64_t end_ns) {
  OutFile f(out_dir / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  std::string s = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []";
  if (!real_imu) {
    s += ",v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],"
         "b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]";
  }
  s += "\n";
  auto pose_cells = [](int64_t t, const SplineState& st) {
    Eigen::Quaterniond q = st.T_world_body.so3().unit_quaternion();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    const Eigen::Vector3d& p = st.T_world_body.translation();
    return fmt::format("{},{},{},{},{},{},{},{}", t, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
  };
  if (!real_imu) {
    for (std::size_t i = 0; i < imu.samples.size(); ++i) {
      const int64_t t = imu.samples[i].t_ns;
      const SplineState st = spline.evaluate(t);
      const Eigen::Vector3d &v = st.v_world, &bg = imu.gyro_bias[i], &ba = imu.accel_bias[i];
      s += pose_cells(t, st) + fmt::format(",{},{},{},{},{},{},{},{},{}\n", v.x(), v.y(), v.z(), bg.x(), bg.y(), bg.z(),
                                           ba.x(), ba.y(), ba.z());
    }
  } else {
    for (int64_t t = std::max(begin_ns, spline.begin_ns()); t <= std::min(end_ns, spline.end_ns()); t += 5'000'000) {
      s += pose_cells(t, spline.evaluate(t)) + "\n";
    }
  }
  f.write(s);
  f.close();
}

void write_sequence_json(const SequenceDescription& d) {
  const SimulationOptions& o = d.options;
  nlohmann::json j;
  j["generator"] = fmt::format("vkvio simulate {}", version());
  j["command_line"] = o.command_line;
  j["seed"] = o.seed;
  j["calibration"] = o.calibration.string();
  j["scene"] = {{"file", o.scene.string()}, {"name", d.scene.name}};
  if (!o.ground_truth.empty()) {
    j["trajectory"] = {{"ground_truth", o.ground_truth.string()}, {"t_start_s", o.t_start_s}, {"t_end_s", o.t_end_s}};
  } else {
    j["trajectory"] = {{"procedural", std::string(procedural_motion_name(o.procedural.motion))},
                       {"duration_s", o.procedural.duration_s},
                       {"still_s", o.procedural.still_s},
                       {"speed_scale", o.procedural.speed_scale}};
  }
  if (d.report.interrupted) j["interrupted"] = true;  // by a signal: the frames so far (absent otherwise)
  j["frames"] = {{"count", d.stamps_ns.size()},
                 {"rate_hz", o.camera_rate_hz},
                 {"first_capture_ns", d.capture_ns.front()},
                 {"last_capture_ns", d.capture_ns.back()}};
  const camera::ImuCalibration& imu = d.calibration.imu;
  if (d.real_imu) {
    j["imu"] = {{"source", o.imu_file.string()}};
  } else {
    j["imu"] = {
        {"source", "synthesised"},
        {"rate_hz", o.imu_rate_hz > 0.0 ? o.imu_rate_hz : imu.imu_update_rate_hz},
        {"noise", o.imu_noise},
        {"gyro_noise_density",
         o.gyro_noise_density >= 0 ? vec(Eigen::Vector3d::Constant(o.gyro_noise_density)) : vec(imu.gyro_noise_std)},
        {"accel_noise_density",
         o.accel_noise_density >= 0 ? vec(Eigen::Vector3d::Constant(o.accel_noise_density)) : vec(imu.accel_noise_std)},
        {"gyro_bias_random_walk",
         o.gyro_bias_walk >= 0 ? vec(Eigen::Vector3d::Constant(o.gyro_bias_walk)) : vec(imu.gyro_bias_std)},
        {"accel_bias_random_walk",
         o.accel_bias_walk >= 0 ? vec(Eigen::Vector3d::Constant(o.accel_bias_walk)) : vec(imu.accel_bias_std)},
        {"gravity_world", vec(kGravityWorld)}};
  }
  nlohmann::json cams = nlohmann::json::array();
  for (std::size_t c = 0; c < d.calibration.num_cameras(); ++c) {
    cams.push_back({{"written_as", fmt::format("cam{}", c)},
                    {"calibration_index", o.cameras.empty() ? static_cast<int>(c) : o.cameras[c]},
                    {"model", std::string(camera::camera_type_name(d.calibration.cameras[c].type()))},
                    {"resolution", {d.calibration.resolution[c].x(), d.calibration.resolution[c].y()}},
                    {"pixels_inside_lens_domain", d.valid_fraction[c]}});
  }
  j["cameras"] = cams;
  j["render"] = {{"supersample", o.quality.supersample},
                 {"edge_samples", o.quality.edge_samples},
                 {"pixel_noise_sigma", o.pixel_noise}};
  j["checks"] = {{"min_clearance_m", d.report.min_clearance_m},
                 {"nearest_object", d.report.nearest_object},
                 {"required_clearance_m", o.clearance_m},
                 {"required_room_margin_m", o.room_margin_m}};
  const Faults& f = o.faults;
  nlohmann::json faults = nlohmann::json::object();
  auto cam_list = [](const std::vector<CameraFrames>& list) {
    nlohmann::json a = nlohmann::json::array();
    for (const CameraFrames& c : list) a.push_back({{"camera", c.camera}, {"frames", c.frames.to_string()}});
    return a;
  };
  if (!f.dropped_frames.empty()) faults["dropped_frames"] = f.dropped_frames.to_string();
  if (!f.dropped_images.empty()) faults["dropped_images"] = cam_list(f.dropped_images);
  if (!f.black.empty()) faults["black"] = cam_list(f.black);
  if (!f.saturated.empty()) faults["saturated"] = cam_list(f.saturated);
  for (const BlindCamera& b : f.blind) faults["blind"].push_back({{"camera", b.camera}, {"from_s", b.from_s}});
  for (const ExposureChange& e : f.exposure)
    faults["exposure"].push_back({{"frames", e.frames.to_string()}, {"gain", e.gain}});
  if (f.motion_blur_ms > 0.0)
    faults["motion_blur"] = {{"exposure_ms", f.motion_blur_ms}, {"samples", f.motion_blur_samples}};
  for (const TimeSpan& g : f.imu_gaps)
    faults["imu_gaps"].push_back({{"start_s", g.start_s}, {"duration_s", g.duration_s}});
  if (f.timestamp_jitter_ms > 0.0) faults["timestamp_jitter_ms"] = f.timestamp_jitter_ms;
  if (f.time_offset_ms != 0.0) faults["camera_time_offset_ms"] = f.time_offset_ms;
  j["faults"] = faults;
  OutFile out(o.out_dir / "sequence.json");
  out.write(j.dump(2) + "\n");
  out.close();
}

}  // namespace vkvio::sim
