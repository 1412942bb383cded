// SPDX-License-Identifier: BSD-3-Clause
// The ros2msg schema texts of the ROS 2 message types VkVIO writes to MCAP: each type's
// definition (fields only, from the public interface definitions) followed by those of the types
// it uses, each after a line of 80 '=' and "MSG: package/Type" — the layout rosbag2 stores in a
// Schema record and Foxglove Studio parses to decode CDR.
#pragma once

#include <string>
#include <string_view>

namespace vkvio::io {

/// The schema for `type` ("sensor_msgs/msg/Image"). Throws vkvio::Error for a type not in the table.
std::string ros2msg_schema(std::string_view type);

}  // namespace vkvio::io
