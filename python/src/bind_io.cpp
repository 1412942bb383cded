// SPDX-License-Identifier: BSD-3-Clause
// Datasets and bags as Python sequences of frames, and trajectory evaluation.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <optional>

#include "numpy_images.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::python {
namespace {

struct PyFrame {
  int64_t t_ns = 0;
  std::size_t index = 0;
  py::list images;
};

PyFrame to_python(FrameSet&& frames) {
  PyFrame f;
  f.t_ns = frames.t_ns;
  f.index = frames.frame_index;
  for (Image16& image : frames.images) f.images.append(image_to_numpy(std::move(image)));
  return f;
}

class PyDataset;

/// Decodes ahead on FrameStream's thread while Python works on the current frame.
class PyFrameIterator {
 public:
  explicit PyFrameIterator(std::shared_ptr<const io::DatasetReader> reader)
      : reader_(std::move(reader)), stream_(std::make_unique<io::FrameStream>(*reader_)) {}
  PyFrame next() {
    std::optional<FrameSet> frames;
    {
      py::gil_scoped_release release;
      frames = stream_->next();
    }
    if (!frames) throw py::stop_iteration();
    return to_python(std::move(*frames));
  }

 private:
  std::shared_ptr<const io::DatasetReader> reader_;  // outlives stream_ (declared first)
  std::unique_ptr<io::FrameStream> stream_;
};

class PyDataset {
 public:
  PyDataset(const std::string& path, const std::string& format, const std::vector<std::string>& topics,
            const std::string& stamps, double pair_tolerance_ms) {
    if (!(pair_tolerance_ms >= 0.0) || !std::isfinite(pair_tolerance_ms)) {
      throw make_error("pair_tolerance_ms {}: expected a finite value >= 0", pair_tolerance_ms);
    }
    io::BagOptions options;
    options.topics = topics;
    options.stamps = io::bag_stamps_from_name(stamps);
    options.pair_tolerance_ns = static_cast<int64_t>(std::llround(pair_tolerance_ms * 1e6));
    py::gil_scoped_release release;  // a bag is read through once on opening
    reader_ = io::open_dataset(path, io::dataset_format_from_name(format), options);
  }

  [[nodiscard]] std::size_t size() const { return reader_->info().num_frames; }
  PyFrame get(std::ptrdiff_t index) const {
    const auto n = static_cast<std::ptrdiff_t>(size());
    if (index < 0) index += n;
    if (index < 0 || index >= n) throw py::index_error(fmt::format("frame {} of {}", index, n));
    FrameSet frames;
    {
      py::gil_scoped_release release;
      frames = reader_->load_frame(static_cast<std::size_t>(index));
    }
    return to_python(std::move(frames));
  }
  [[nodiscard]] PyFrameIterator iter() const { return PyFrameIterator(reader_); }

  [[nodiscard]] py::dict info() const {
    const io::DatasetInfo& i = reader_->info();
    py::dict d;
    d["format"] = std::string(io::dataset_format_name(i.format));
    d["path"] = i.root.string();
    d["num_cameras"] = i.num_cameras;
    d["camera_names"] = i.camera_names;
    std::vector<std::pair<int, int>> resolution;
    for (const auto& r : i.resolution) resolution.emplace_back(r.x(), r.y());
    d["resolution"] = resolution;
    d["num_frames"] = i.num_frames;
    d["notes"] = i.notes;
    return d;
  }
  [[nodiscard]] py::array_t<int64_t> timestamps_ns() const {
    const auto& t = reader_->frame_timestamps_ns();
    return py::array_t<int64_t>(static_cast<py::ssize_t>(t.size()), t.data());
  }
  /// (t_ns int64 [N], gyro [N, 3], accel [N, 3]).
  [[nodiscard]] py::tuple imu() const {
    const auto& samples = reader_->imu();
    const auto n = static_cast<py::ssize_t>(samples.size());
    py::array_t<int64_t> t(n);
    py::array_t<double> gyro({n, py::ssize_t{3}});
    py::array_t<double> accel({n, py::ssize_t{3}});
    auto tv = t.mutable_unchecked<1>();
    auto gv = gyro.mutable_unchecked<2>();
    auto av = accel.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      const ImuSample& s = samples[static_cast<std::size_t>(i)];
      tv(i) = s.t_ns;
      for (py::ssize_t k = 0; k < 3; ++k) {
        gv(i, k) = s.gyro_rad_s[k];
        av(i, k) = s.accel_m_s2[k];
      }
    }
    return py::make_tuple(t, gyro, accel);
  }
  /// [N, 8]: t_ns, px, py, pz, qw, qx, qy, qz (the EuRoC columns; t_ns as float64 loses nothing below 2^53 ns).
  [[nodiscard]] py::array_t<double> ground_truth() const {
    const auto& poses = reader_->ground_truth();
    py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{8}});
    auto v = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto r = static_cast<py::ssize_t>(i);
      const Eigen::Vector3d& p = poses[i].T_world_imu.translation();
      const Eigen::Quaterniond& q = poses[i].T_world_imu.unit_quaternion();
      const double row[8] = {static_cast<double>(poses[i].t_ns), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
      for (py::ssize_t k = 0; k < 8; ++k) v(r, k) = row[k];
    }
    return out;
  }

 private:
  std::shared_ptr<const io::DatasetReader> reader_;
};

/// A path, or an [N, 8] array (t_ns, px, py, pz, qw, qx, qy, qz).
io::Trajectory trajectory_from(const py::object& value, const char* what) {
  if (py::isinstance<py::str>(value)) return io::read_trajectory(value.cast<std::string>());
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(1) != 8) {
    throw make_error("{}: expected a trajectory file path or an N x 8 array (t_ns, px, py, pz, qw, qx, qy, qz)", what);
  }
  io::Trajectory t;
  auto v = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    const Eigen::Quaterniond q(v(i, 4), v(i, 5), v(i, 6), v(i, 7));
    if (std::abs(q.norm() - 1.0) > 1e-2)
      throw make_error("{}: row {} has a quaternion of norm {:.4f}", what, i, q.norm());
    t.poses.push_back({static_cast<int64_t>(std::llround(v(i, 0))), SE3d(q.normalized(), {v(i, 1), v(i, 2), v(i, 3)})});
  }
  return t;
}

}  // namespace

void bind_io(py::module_& m) {
  py::class_<PyFrame>(m, "Frame", "One frame set: its time and one uint16 image per camera")
      .def_readonly("t_ns", &PyFrame::t_ns)
      .def_readonly("index", &PyFrame::index)
      .def_readonly("images", &PyFrame::images);

  py::class_<PyFrameIterator>(m, "FrameIterator")
      .def("__iter__", [](PyFrameIterator& it) -> PyFrameIterator& { return it; })
      .def("__next__", &PyFrameIterator::next);

  py::class_<PyDataset>(m, "Dataset", "A dataset folder or ROS bag; frames decoded on demand")
      .def(py::init<const std::string&, const std::string&, const std::vector<std::string>&, const std::string&,
                    double>(),
           py::arg("path"), py::arg("format") = "auto", py::arg("topics") = std::vector<std::string>{},
           py::arg("stamps") = "header", py::arg("pair_tolerance_ms") = 5.0)
      .def("__len__", &PyDataset::size)
      .def("__getitem__", &PyDataset::get)
      .def("__iter__", &PyDataset::iter)
      .def_property_readonly("info", &PyDataset::info)
      .def_property_readonly("timestamps_ns", &PyDataset::timestamps_ns)
      .def_property_readonly("imu", &PyDataset::imu, "(t_ns [N], gyro [N,3] rad/s, accel [N,3] m/s^2)")
      .def_property_readonly("ground_truth", &PyDataset::ground_truth, "[N, 8]: t_ns, px, py, pz, qw, qx, qy, qz");

  m.def(
      "_evaluate_json",
      [](const py::object& estimate, const py::object& ground_truth, const std::string& align, std::size_t rte_delta) {
        eval::TrajectoryEvalOptions options;
        options.alignment = eval::parse_alignment_mode(align);
        options.rte_delta_frames = rte_delta;
        const io::Trajectory est = trajectory_from(estimate, "estimate");
        const io::Trajectory gt = trajectory_from(ground_truth, "ground truth");
        return eval::to_json(eval::evaluate_trajectory(est, gt, options)).dump();
      },
      py::arg("estimate"), py::arg("ground_truth"), py::arg("align") = "se3", py::arg("rte_delta") = 6);
}

}  // namespace vkvio::python
