// SPDX-License-Identifier: BSD-3-Clause
// Turning the pixels of a sensor_msgs/Image or CompressedImage into VkVIO's 16-bit grey image.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "vkvio/core/image.hpp"
#include "vkvio/io/ros_messages.hpp"

namespace vkvio::io {

/// Raw encodings read: "mono8, 8UC1, mono16, 16UC1, rgb8, bgr8, rgba8, bgra8".
[[nodiscard]] const char* handled_image_encodings();
[[nodiscard]] bool is_handled_image_encoding(const std::string& encoding);

/// 8-bit grey → value << 8 (Basalt's convention), 16-bit grey copied (either byte order), colour →
/// luma Y = 0.299 R + 0.587 G + 0.114 B in OpenCV's fixed point, then << 8. Throws vkvio::Error
/// starting with `where` for an encoding not handled or a step too small for the width.
[[nodiscard]] Image16 decode_raw_image(const RosImageMessage& message, const std::string& where);

/// PNG (by its signature; as read_png_as_u16: colour keeps its first channel, like a dataset
/// folder's PNG) or JPEG (decoded to grey by libjpeg). Anything else throws naming the format.
[[nodiscard]] Image16 decode_compressed_image(const RosCompressedImageMessage& message, const std::string& where);

}  // namespace vkvio::io
