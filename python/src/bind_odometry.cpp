// SPDX-License-Identifier: BSD-3-Clause
// Calibration, the Odometry pipeline and the frontend alone. The GIL is released while C++ works
// (pushing a frame runs or queues the frontend and backend); no pipeline thread touches Python:
// results are handed over on the caller's thread, in push_frames(), finish() and results().
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>

#include "numpy_images.hpp"
#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::python {
namespace {

struct Configs {
  frontend::FrontendConfig frontend;
  backend::BackendConfig backend;
};

/// Basalt config JSON (or the defaults) with the preset applied, as `vkvio run` builds them.
Configs load_configs(const std::optional<std::string>& path, const std::string& preset) {
  if (preset != "default" && preset != "lite") throw make_error("preset '{}': expected default or lite", preset);
  Configs c;
  if (path) {
    c.frontend = frontend::load_frontend_config(*path);
    c.backend = backend::load_backend_config(*path);
  }
  if (preset == "lite") {
    frontend::apply_lite_preset(c.frontend);
    backend::apply_lite_preset(c.backend);
  }
  c.frontend.validate();
  c.backend.validate();
  return c;
}

template <typename Derived>
py::array_t<double> matrix_to_numpy(const Eigen::MatrixBase<Derived>& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) view(r, c) = m(r, c);
  return out;
}

py::array_t<double> to_numpy(const Eigen::Vector3d& v) {
  py::array_t<double> out(3);
  for (int i = 0; i < 3; ++i) out.mutable_at(i) = v[i];
  return out;
}

/// N x 3, one row per point (also 0 x 3).
py::array_t<double> points_to_numpy(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < view.shape(0); ++i)
    for (py::ssize_t k = 0; k < 3; ++k) view(i, k) = points[static_cast<std::size_t>(i)][k];
  return out;
}

class PyOdometry {
 public:
  PyOdometry(const camera::Calibration& calib, const std::optional<std::string>& config, const std::string& kind,
             bool sync, const std::string& preset, py::object on_result, bool covariance, bool landmarks)
      : on_result_(std::move(on_result)) {
    Configs c = load_configs(config, preset);
    // As `vkvio run --covariance` and `--export`: each costs backend time, so off unless asked.
    c.backend.compute_covariance = covariance;
    c.backend.report_landmarks = landmarks;
    odometry::OdometryConfig oc = odometry::OdometryConfig::from(c.frontend, c.backend);
    oc.synchronous = sync;
    // As `vkvio run` (the same wiring: the backend's depth guess reaches the frontend).
    odometry_ = odometry::make_odometry(oc, c.frontend, calib, kind);
    frontend_name_ = odometry_->frontend().name();
  }

  void push_imu(int64_t t_ns, const std::array<double, 3>& gyro, const std::array<double, 3>& accel) {
    const ImuSample sample{t_ns, {gyro[0], gyro[1], gyro[2]}, {accel[0], accel[1], accel[2]}};
    py::gil_scoped_release release;
    odometry_->push_imu(sample);
  }

  void push_frames(int64_t t_ns, const py::sequence& images) {
    FrameSet frames;
    frames.t_ns = t_ns;
    frames.frame_index = next_index_++;
    frames.images = images_from_numpy(images);
    {
      py::gil_scoped_release release;
      odometry_->push_frame_set(std::move(frames));
    }
    hand_over();
  }

  void finish() {
    {
      py::gil_scoped_release release;
      odometry_->finish();
    }
    hand_over();
  }

  std::vector<odometry::FrameResult> results() {
    hand_over();
    return std::exchange(pending_, {});
  }

  [[nodiscard]] const std::string& frontend_name() const { return frontend_name_; }
  [[nodiscard]] std::string health() const {
    const odometry::Health h = odometry_->health();
    const char* state = h.state == odometry::HealthState::Tracking         ? "tracking"
                        : h.state == odometry::HealthState::Reinitialising ? "reinitialising"
                                                                           : "not initialised";
    return h.reason.empty() ? state : fmt::format("{}: {}", state, h.reason);
  }

 private:
  /// Results ready so far go to the callback, or wait for results().
  void hand_over() {
    std::vector<odometry::FrameResult> ready = odometry_->take_results();
    if (on_result_.is_none()) {
      for (auto& r : ready) pending_.push_back(std::move(r));
      return;
    }
    for (auto& r : ready) on_result_(std::move(r));
  }

  std::unique_ptr<odometry::Odometry> odometry_;
  std::string frontend_name_;
  std::vector<odometry::FrameResult> pending_;
  py::object on_result_;
  std::size_t next_index_ = 0;
};

class PyFrontend {
 public:
  PyFrontend(const camera::Calibration& calib, const std::optional<std::string>& config, const std::string& kind,
             const std::string& preset)
      : frontend_(frontend::make_frontend(kind, load_configs(config, preset).frontend, calib)) {}

  py::list process(int64_t t_ns, const py::sequence& images) {
    FrameSet frames;
    frames.t_ns = t_ns;
    frames.frame_index = next_index_++;
    frames.images = images_from_numpy(images);
    FrameObservations obs;
    {
      py::gil_scoped_release release;
      obs = frontend_->process(frames);
    }
    py::list cameras;
    for (const std::vector<Keypoint>& keypoints : obs.cams) {
      const auto n = static_cast<py::ssize_t>(keypoints.size());
      py::array_t<uint64_t> ids(n);
      py::array_t<float> xy({n, py::ssize_t{2}});
      py::array_t<float> score(n);
      auto id_view = ids.mutable_unchecked<1>();
      auto xy_view = xy.mutable_unchecked<2>();
      auto score_view = score.mutable_unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i) {
        const Keypoint& k = keypoints[static_cast<std::size_t>(i)];
        id_view(i) = k.id;
        xy_view(i, 0) = k.px.x();
        xy_view(i, 1) = k.px.y();
        score_view(i) = k.score;
      }
      py::dict cam;
      cam["ids"] = ids;
      cam["xy"] = xy;
      cam["score"] = score;
      cameras.append(cam);
    }
    return cameras;
  }

  [[nodiscard]] py::dict last_times_ms() const {
    const FrontendStageTimes& t = frontend_->last_times();
    py::dict d;
    d["pyramid"] = t.pyramid_ms;
    d["tracking"] = t.tracking_ms;
    d["detection"] = t.detection_ms;
    d["matching"] = t.matching_ms;
    d["total"] = t.total_ms;
    return d;
  }
  [[nodiscard]] std::string name() const { return frontend_->name(); }

 private:
  std::unique_ptr<frontend::Frontend> frontend_;
  std::size_t next_index_ = 0;
};

}  // namespace

void bind_odometry(py::module_& m) {
  py::class_<camera::Calibration>(m, "Calibration", "Camera rig and IMU calibration")
      .def_static(
          "load", [](const std::string& path) { return io::load_calibration(path); }, py::arg("path"),
          "Basalt JSON, EuRoC sensor.yaml folder, Kalibr YAML or KITTI calib file")
      .def_property_readonly("num_cameras", &camera::Calibration::num_cameras)
      .def_property_readonly("resolution",
                             [](const camera::Calibration& c) {
                               std::vector<std::pair<int, int>> r;
                               for (const auto& v : c.resolution) r.emplace_back(v.x(), v.y());
                               return r;
                             })
      .def_property_readonly("T_imu_cam", [](const camera::Calibration& c) {
        py::list out;
        for (const SE3d& T : c.T_imu_cam) out.append(matrix_to_numpy(T.matrix()));
        return out;
      });

  py::class_<backend::PoseEstimate>(m, "Pose", "Estimated IMU (body) pose in the world")
      .def_readonly("t_ns", &backend::PoseEstimate::t_ns)
      .def_property_readonly("T_world_imu",
                             [](const backend::PoseEstimate& p) { return matrix_to_numpy(p.T_world_imu.matrix()); })
      .def_property_readonly("position",
                             [](const backend::PoseEstimate& p) { return to_numpy(p.T_world_imu.translation()); })
      .def_property_readonly("quaternion_wxyz",
                             [](const backend::PoseEstimate& p) {
                               const Eigen::Quaterniond& q = p.T_world_imu.unit_quaternion();
                               return std::array<double, 4>{q.w(), q.x(), q.y(), q.z()};
                             })
      .def_property_readonly("velocity", [](const backend::PoseEstimate& p) { return to_numpy(p.v_world_imu); })
      .def_property_readonly("bias_gyro", [](const backend::PoseEstimate& p) { return to_numpy(p.bias_gyro); })
      .def_property_readonly("bias_accel", [](const backend::PoseEstimate& p) { return to_numpy(p.bias_accel); })
      .def_readonly("is_keyframe", &backend::PoseEstimate::is_keyframe)
      .def_readonly("num_landmarks", &backend::PoseEstimate::num_landmarks)
      .def_property_readonly(
          "covariance",
          [](const backend::PoseEstimate& p) -> py::object {
            if (!p.covariance) return py::none();
            return matrix_to_numpy(*p.covariance);
          },
          "15 x 15 marginal covariance of the newest state (position, rotation, velocity, gyro bias, accel bias) or "
          "None (not asked for, or not determined yet)")
      .def_property_readonly(
          "landmarks_world", [](const backend::PoseEstimate& p) { return points_to_numpy(p.landmarks_world); },
          "N x 3 landmarks of the window in the world frame, m (0 x 3 unless asked for)");

  py::class_<odometry::FrameResult>(m, "FrameResult", "What the pipeline did with one pushed frame")
      .def_readonly("frame_index", &odometry::FrameResult::frame_index)
      .def_readonly("t_ns", &odometry::FrameResult::t_ns)
      .def_property_readonly("status",
                             [](const odometry::FrameResult& r) { return odometry::frame_status_name(r.status); })
      .def_readonly("pose", &odometry::FrameResult::pose, "Pose or None (not initialised, dropped, skipped)")
      .def_readonly("tracked_points", &odometry::FrameResult::tracked_points)
      .def_readonly("num_landmarks", &odometry::FrameResult::num_landmarks)
      .def_readonly("is_keyframe", &odometry::FrameResult::is_keyframe)
      .def_property_readonly("frontend_ms", [](const odometry::FrameResult& r) { return r.frontend_times.total_ms; })
      .def_readonly("backend_ms", &odometry::FrameResult::backend_ms)
      .def_readonly("end_to_end_ms", &odometry::FrameResult::end_to_end_ms);

  py::class_<PyOdometry>(m, "Odometry", "The VIO pipeline: push IMU samples and frames, get poses")
      .def(py::init<const camera::Calibration&, const std::optional<std::string>&, const std::string&, bool,
                    const std::string&, py::object, bool, bool>(),
           py::arg("calib"), py::arg("config") = py::none(), py::arg("frontend") = "cpu", py::arg("sync") = false,
           py::arg("preset") = "default", py::arg("on_result") = py::none(), py::arg("covariance") = false,
           py::arg("landmarks") = false,
           "config: Basalt config JSON path or None; frontend: 'cpu' or 'vulkan'; sync: frontend and backend on the "
           "caller's thread (the same output bit for bit on every run); on_result(FrameResult) is called on the "
           "caller's thread from push_frames() and finish(); covariance, landmarks: poses carry the newest state's "
           "covariance and the window's landmarks (each costs backend time)")
      .def("push_imu", &PyOdometry::push_imu, py::arg("t_ns"), py::arg("gyro"), py::arg("accel"),
           "One IMU sample: gyro [rad/s] and accel [m/s^2] in the IMU frame")
      .def("push_frames", &PyOdometry::push_frames, py::arg("t_ns"), py::arg("images"),
           "One synchronised frame: a list of 2-D uint8 or uint16 numpy images, one per camera")
      .def("finish", &PyOdometry::finish, "No more input: processes what is queued")
      .def("results", &PyOdometry::results, "Results ready since the last call (without on_result)")
      .def_property_readonly("frontend_name", &PyOdometry::frontend_name)
      .def_property_readonly("health", &PyOdometry::health);

  py::class_<PyFrontend>(m, "Frontend", "The image frontend alone: keypoints tracked across frames")
      .def(py::init<const camera::Calibration&, const std::optional<std::string>&, const std::string&,
                    const std::string&>(),
           py::arg("calib"), py::arg("config") = py::none(), py::arg("kind") = "cpu", py::arg("preset") = "default")
      .def("process", &PyFrontend::process, py::arg("t_ns"), py::arg("images"),
           "Tracks one frame; per camera a dict of numpy arrays: ids (uint64), xy (N x 2 float32 px), score")
      .def_property_readonly("last_times_ms", &PyFrontend::last_times_ms)
      .def_property_readonly("name", &PyFrontend::name);
}

}  // namespace vkvio::python
