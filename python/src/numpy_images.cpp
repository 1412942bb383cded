// SPDX-License-Identifier: BSD-3-Clause
#include "numpy_images.hpp"

#include <fmt/format.h>

#include <cstdint>

#include "vkvio/core/error.hpp"

namespace vkvio::python {

namespace {

template <typename T>
Image16 copy_image(const py::array& array, int shift) {
  const auto height = static_cast<int>(array.shape(0));
  const auto width = static_cast<int>(array.shape(1));
  Image16 image(width, height);
  const auto* base = static_cast<const char*>(array.data());
  for (int y = 0; y < height; ++y) {
    const char* row = base + y * array.strides(0);
    uint16_t* out = image.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    for (int x = 0; x < width; ++x) {
      out[x] = static_cast<uint16_t>(*reinterpret_cast<const T*>(row + x * array.strides(1)) << shift);
    }
  }
  return image;
}

}  // namespace

Image16 image_from_numpy(const py::handle& handle, const std::string& what) {
  if (!py::isinstance<py::array>(handle)) throw make_error("{}: expected a numpy array", what);
  const auto array = py::reinterpret_borrow<py::array>(handle);
  if (array.ndim() != 2)
    throw make_error("{}: expected a 2-D (height, width) array, got {} dimensions", what, array.ndim());
  if (array.shape(0) <= 0 || array.shape(1) <= 0 || array.shape(0) > (1 << 16) || array.shape(1) > (1 << 16)) {
    throw make_error("{}: image size {}x{} is not usable", what, array.shape(1), array.shape(0));
  }
  // Reading a uint16 at an odd address is undefined behaviour: such a view must be copied first.
  const auto address = reinterpret_cast<std::uintptr_t>(array.data());
  const auto item = static_cast<std::uintptr_t>(array.itemsize());
  if (address % item != 0 || array.strides(0) % array.itemsize() != 0 || array.strides(1) % array.itemsize() != 0) {
    throw make_error(
        "{}: the array's elements are not aligned in memory (strides {}, {}): pass np.ascontiguousarray(image)", what,
        array.strides(0), array.strides(1));
  }
  if (array.dtype().is(py::dtype::of<uint8_t>())) return copy_image<uint8_t>(array, 8);
  if (array.dtype().is(py::dtype::of<uint16_t>())) return copy_image<uint16_t>(array, 0);
  throw make_error("{}: dtype {} is not handled (expected uint8 or uint16)", what, std::string(py::str(array.dtype())));
}

std::vector<Image16> images_from_numpy(const py::sequence& arrays) {
  std::vector<Image16> images;
  images.reserve(arrays.size());
  for (std::size_t i = 0; i < arrays.size(); ++i)
    images.push_back(image_from_numpy(arrays[i], fmt::format("images[{}]", i)));
  return images;
}

py::array_t<uint16_t> image_to_numpy(Image16&& image) {
  auto* owned = new Image16(std::move(image));
  py::capsule owner(owned, [](void* p) { delete static_cast<Image16*>(p); });
  const auto width = static_cast<py::ssize_t>(owned->width());
  const auto height = static_cast<py::ssize_t>(owned->height());
  return py::array_t<uint16_t>(
      {height, width}, {width * static_cast<py::ssize_t>(sizeof(uint16_t)), static_cast<py::ssize_t>(sizeof(uint16_t))},
      owned->data(), owner);
}

}  // namespace vkvio::python
