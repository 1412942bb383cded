// SPDX-License-Identifier: BSD-3-Clause
// Small helpers the Python layer (python/vkvio/*.py) builds on: the camera models' parameter
// names (Calibration.from_arrays) and writing a calibration back as Basalt JSON (to_dict, save).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/camera/camera_model.hpp"
#include "vkvio/io/calibration_io.hpp"

namespace vkvio::python {

namespace py = pybind11;

void bind_extras(py::module_& m) {
  m.def(
      "_camera_param_names",
      [](const std::string& model) { return camera::param_names(camera::camera_type_from_name(model)); },
      py::arg("model"), "Parameter names of a camera model, in the order of its parameter vector");
  m.def(
      "_save_calibration_json",
      [](const camera::Calibration& calib, const std::string& path) { io::save_calibration_json(calib, path); },
      py::arg("calib"), py::arg("path"), "Writes Basalt's calibration JSON");
}

}  // namespace vkvio::python
