// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/ros2_schemas.hpp"

#include <set>
#include <utility>
#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

struct Definition {
  std::string_view type;  ///< "package/Type", as a MSG: line names it
  std::string_view fields;
};

// Field types are fully qualified so that a reader need not resolve package-relative names.
constexpr Definition kDefinitions[] = {
    {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
    {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
    {"std_msgs/Float64", "float64 data\n"},
    {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
    {"geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"},
    {"geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance\n"},
    {"geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"},
    {"geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n"},
    {"geometry_msgs/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose\n"},
    {"geometry_msgs/Transform", "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n"},
    {"geometry_msgs/TransformStamped",
     "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n"},
    {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
    {"nav_msgs/Odometry",
     "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
     "geometry_msgs/TwistWithCovariance twist\n"},
    {"nav_msgs/Path", "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n"},
    {"sensor_msgs/Image",
     "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\n"
     "uint8[] data\n"},
    {"sensor_msgs/CompressedImage", "std_msgs/Header header\nstring format\nuint8[] data\n"},
    {"sensor_msgs/Imu",
     "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
     "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
     "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"},
    {"sensor_msgs/PointField",
     "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\n"
     "uint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n"},
    {"sensor_msgs/PointCloud2",
     "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n"
     "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"},
};

const Definition* find_definition(std::string_view type) {
  for (const Definition& d : kDefinitions) {
    if (d.type == type) return &d;
  }
  return nullptr;
}

/// The message types a definition's fields use, in order of first use ("float64[36]" is primitive).
std::vector<std::string_view> used_types(std::string_view fields) {
  std::vector<std::string_view> used;
  std::size_t pos = 0;
  while (pos < fields.size()) {
    const std::size_t end = fields.find('\n', pos);
    const std::string_view line = fields.substr(pos, end - pos);
    std::string_view type = line.substr(0, line.find(' '));
    type = type.substr(0, type.find('['));
    if (type.find('/') != std::string_view::npos) used.push_back(type);
    pos = end + 1;
  }
  return used;
}

void collect(std::string_view type, std::vector<std::string_view>& order, std::set<std::string_view>& seen) {
  const Definition* d = find_definition(type);
  VKVIO_ENSURE(d != nullptr, "no definition of {}", type);
  for (const std::string_view used : used_types(d->fields)) {
    if (seen.insert(used).second) {
      order.push_back(used);
      collect(used, order, seen);
    }
  }
}

}  // namespace

std::string ros2msg_schema(std::string_view type) {
  // "sensor_msgs/msg/Image" → "sensor_msgs/Image".
  std::string short_name(type);
  if (const std::size_t at = short_name.find("/msg/"); at != std::string::npos) short_name.erase(at, 4);
  const Definition* top = find_definition(short_name);
  if (top == nullptr) throw make_error("no ros2msg schema for message type '{}'", type);
  std::string text(top->fields);
  std::vector<std::string_view> order;
  std::set<std::string_view> seen{top->type};
  collect(top->type, order, seen);
  for (const std::string_view used : order) {
    text += std::string(80, '=');
    text += "\nMSG: ";
    text += used;
    text += '\n';
    text += find_definition(used)->fields;
  }
  return text;
}

}  // namespace vkvio::io
