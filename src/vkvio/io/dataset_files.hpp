// SPDX-License-Identifier: BSD-3-Clause
// Small file-system and image checks shared by the dataset readers.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

namespace vkvio::io {

/// Like std::filesystem::is_directory / is_regular_file, but false instead of throwing on errors.
bool is_directory_noexcept(const std::filesystem::path& path);
bool is_file_noexcept(const std::filesystem::path& path);

/// Throws naming `path` when a frame's image size [width, height] differs from the camera's first frame.
void check_frame_image_size(const Eigen::Vector2i& size, const std::filesystem::path& path,
                            const Eigen::Vector2i& expected_size, const std::string& camera_name);

}  // namespace vkvio::io
