// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace vkvio {

/// Non-owning view of a 2-D image with a row stride in pixels (sub-images share the parent's memory).
template <typename T>
struct ImageView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride_px = 0;

  [[nodiscard]] bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
  T& operator()(int x, int y) const { return data[static_cast<std::ptrdiff_t>(y) * stride_px + x]; }
  T* row(int y) const { return data + static_cast<std::ptrdiff_t>(y) * stride_px; }
  /// The sub-image [x, x+w) × [y, y+h); the caller guarantees it lies inside this view.
  [[nodiscard]] ImageView sub(int x, int y, int w, int h) const { return {&(*this)(x, y), w, h, stride_px}; }
  operator ImageView<const T>() const { return {data, width, height, stride_px}; }
};

/// Owning, contiguous image (stride == width). Pixel (x, y) is column x, row y.
template <typename T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, T fill = T{})
      : width_(width), height_(height), pixels_(static_cast<std::size_t>(width) * height, fill) {}

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] bool empty() const { return pixels_.empty(); }
  [[nodiscard]] std::size_t size() const { return pixels_.size(); }

  T& operator()(int x, int y) { return pixels_[static_cast<std::size_t>(y) * width_ + x]; }
  const T& operator()(int x, int y) const { return pixels_[static_cast<std::size_t>(y) * width_ + x]; }

  T* data() { return pixels_.data(); }
  const T* data() const { return pixels_.data(); }
  std::span<T> pixels() { return pixels_; }
  std::span<const T> pixels() const { return pixels_; }

  ImageView<T> view() { return {pixels_.data(), width_, height_, width_}; }
  ImageView<const T> view() const { return {pixels_.data(), width_, height_, width_}; }

  bool operator==(const Image& other) const = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<T> pixels_;
};

/// Basalt's pixel type: 16-bit grey; 8-bit input is shifted left by 8.
using Image16 = Image<uint16_t>;
using Image8 = Image<uint8_t>;

}  // namespace vkvio
