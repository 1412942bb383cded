// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_files.hpp"

#include "vkvio/core/error.hpp"

namespace vkvio::io {

bool is_directory_noexcept(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

bool is_file_noexcept(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

void check_frame_image_size(const Eigen::Vector2i& size, const std::filesystem::path& path,
                            const Eigen::Vector2i& expected_size, const std::string& camera_name) {
  if (size != expected_size) {
    throw make_error(
        "{}: image is {}x{} but the first frame of {} is {}x{}; every frame of a camera must have the "
        "same size",
        path.string(), size.x(), size.y(), camera_name, expected_size.x(), expected_size.y());
  }
}

}  // namespace vkvio::io
