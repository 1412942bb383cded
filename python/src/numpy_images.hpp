// SPDX-License-Identifier: BSD-3-Clause
// numpy ⇄ VkVIO images. Into C++: a 2-D uint8 or uint16 array of any strides is copied into the
// pipeline's owning 16-bit image (8-bit values << 8, as every reader does). Out of C++: the image
// is moved onto the heap and the numpy array views it, owned by a capsule: no pixel is copied.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "vkvio/core/image.hpp"

namespace vkvio::python {

namespace py = pybind11;

/// Throws vkvio::Error naming `what` for an array that is not 2-D uint8/uint16.
Image16 image_from_numpy(const py::handle& array, const std::string& what);
std::vector<Image16> images_from_numpy(const py::sequence& arrays);

/// A (height, width) uint16 array owning `image`.
py::array_t<uint16_t> image_to_numpy(Image16&& image);

}  // namespace vkvio::python
