// SPDX-License-Identifier: BSD-3-Clause
// The ROS message decoders (sensor_msgs Image, CompressedImage, Imu and the header stamp) on the
// bytes of one message, in ROS 1 serialisation or CDR (ROS 2). The first byte picks the decoder
// and the wire format; the rest is the message.
#include "vkvio/io/ros_messages.hpp"
#include "../fuzz_target.hpp"

VKVIO_FUZZ_TARGET(ros_messages) {
  namespace fz = vkvio::fuzz;
  namespace io = vkvio::io;
  // Named members, not a structured binding: the lambda below uses them, and clang before 16
  // (the libFuzzer build's) refuses to capture a structured binding.
  const fz::Selected selected = fz::select(data, 8);
  const std::size_t choice = selected.choice;
  const std::span<const uint8_t> rest = selected.rest;
  const io::RosWireFormat format = choice % 2 == 0 ? io::RosWireFormat::Ros1 : io::RosWireFormat::Cdr;
  const std::string where = "fuzz.bag: message 0 on /topic";
  fz::expect_clean_errors([&] {
    switch (choice / 2) {
      case 0: {
        const io::RosImageMessage image = io::decode_ros_image(rest, format, where);
        // The pixels must lie inside the message: touch the first and the last byte.
        if (!image.data.empty()) (void)(image.data.front() + image.data.back());
        break;
      }
      case 1: {
        const io::RosCompressedImageMessage image = io::decode_ros_compressed_image(rest, format, where);
        if (!image.data.empty()) (void)(image.data.front() + image.data.back());
        break;
      }
      case 2: (void)io::decode_ros_imu(rest, format, where); break;
      default: (void)io::decode_ros_header_stamp_ns(rest, format, where); break;
    }
  });
}
