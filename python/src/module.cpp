// SPDX-License-Identifier: BSD-3-Clause
// The compiled part of the `vkvio` Python package; python/vkvio/__init__.py wraps it.
#include <pybind11/pybind11.h>

#include "vkvio/core/error.hpp"
#include "vkvio/core/version.hpp"

namespace vkvio::python {
namespace py = pybind11;
void bind_odometry(py::module_& m);
void bind_io(py::module_& m);
void bind_extras(py::module_& m);
}  // namespace vkvio::python

PYBIND11_MODULE(_vkvio, m) {
  m.doc() = "VkVIO visual-inertial odometry (compiled core)";
  m.attr("__version__") = std::string(vkvio::version());
  // vkvio::Error carries a one-line message naming the file and field: a ValueError subclass.
  pybind11::register_exception<vkvio::Error>(m, "Error", PyExc_ValueError);
  vkvio::python::bind_odometry(m);
  vkvio::python::bind_io(m);
  vkvio::python::bind_extras(m);
}
