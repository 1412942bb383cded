// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/mcap_dataset_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <system_error>

#include "vkvio/core/error.hpp"
#include "vkvio/io/cdr_writer.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/ros2_schemas.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

std::vector<uint8_t> cdr_image(const Image16& image, int64_t t_ns, const std::string& frame_id) {
  const bool eight_bit =
      std::all_of(image.pixels().begin(), image.pixels().end(), [](uint16_t v) { return (v & 0xFF) == 0; });
  const auto width = static_cast<uint32_t>(image.width());
  CdrWriter w;
  w.header(t_ns, frame_id);
  w.put<uint32_t>(static_cast<uint32_t>(image.height())).put<uint32_t>(width);
  w.str(eight_bit ? "mono8" : "mono16");
  w.put<uint8_t>(0);  // little-endian
  w.put<uint32_t>(eight_bit ? width : 2 * width);
  std::vector<uint8_t> pixels(image.pixels().size() * (eight_bit ? 1 : 2));
  for (std::size_t i = 0; i < image.pixels().size(); ++i) {
    const uint16_t v = image.pixels()[i];
    if (eight_bit) {
      pixels[i] = static_cast<uint8_t>(v >> 8);
    } else {
      pixels[2 * i] = static_cast<uint8_t>(v & 0xFF);
      pixels[2 * i + 1] = static_cast<uint8_t>(v >> 8);
    }
  }
  w.octets(pixels);
  return w.take();
}

std::vector<uint8_t> cdr_imu(const ImuSample& sample) {
  CdrWriter w;
  w.header(sample.t_ns, "imu0");
  // Orientation unknown: a quaternion of zeros with covariance[0] = -1, as the message's comment asks.
  for (int i = 0; i < 4; ++i) w.put<double>(0.0);
  w.put<double>(-1.0);
  for (int i = 1; i < 9; ++i) w.put<double>(0.0);
  for (int i = 0; i < 3; ++i) w.put<double>(sample.gyro_rad_s[i]);
  for (int i = 0; i < 9; ++i) w.put<double>(0.0);
  for (int i = 0; i < 3; ++i) w.put<double>(sample.accel_m_s2[i]);
  for (int i = 0; i < 9; ++i) w.put<double>(0.0);
  return w.take();
}

}  // namespace

McapWriteStats write_mcap_dataset(const DatasetReader& dataset, const fs::path& out, const McapWriterOptions& options,
                                  const std::function<void(std::size_t, std::size_t)>& on_frame) {
  std::error_code ec;
  if (fs::exists(out, ec)) throw make_error("{}: already exists; give a new output file", out.string());
  const DatasetInfo& info = dataset.info();
  McapWriter writer(out, options);
  const uint16_t image_schema =
      writer.add_schema("sensor_msgs/msg/Image", "ros2msg", ros2msg_schema("sensor_msgs/msg/Image"));
  const uint16_t imu_schema =
      writer.add_schema("sensor_msgs/msg/Imu", "ros2msg", ros2msg_schema("sensor_msgs/msg/Imu"));
  std::vector<uint16_t> cameras;
  for (std::size_t cam = 0; cam < info.num_cameras; ++cam) {
    cameras.push_back(writer.add_channel(fmt::format("/cam{}/image_raw", cam), "cdr", image_schema));
  }
  const uint16_t imu_channel = writer.add_channel("/imu0", "cdr", imu_schema);

  McapWriteStats stats;
  const std::vector<ImuSample>& imu = dataset.imu();
  const auto write_imu_until = [&](int64_t t_ns, bool inclusive) {
    while (stats.imu_samples < imu.size() &&
           (imu[stats.imu_samples].t_ns < t_ns || (inclusive && imu[stats.imu_samples].t_ns == t_ns))) {
      const ImuSample& s = imu[stats.imu_samples++];
      if (s.t_ns < 0)
        throw make_error("{}: IMU sample {} has a negative time {} ns", out.string(), stats.imu_samples - 1, s.t_ns);
      writer.write(imu_channel, static_cast<uint64_t>(s.t_ns), static_cast<uint64_t>(s.t_ns), cdr_imu(s));
    }
  };
  FrameStream stream(dataset);
  while (std::optional<FrameSet> frame = stream.next()) {
    if (frame->t_ns < 0)
      throw make_error("{}: frame {} has a negative time {} ns", out.string(), frame->frame_index, frame->t_ns);
    write_imu_until(frame->t_ns, true);
    for (std::size_t cam = 0; cam < info.num_cameras; ++cam) {
      writer.write(cameras[cam], static_cast<uint64_t>(frame->t_ns), static_cast<uint64_t>(frame->t_ns),
                   cdr_image(frame->images[cam], frame->t_ns, fmt::format("cam{}", cam)));
    }
    ++stats.frames;
    if (on_frame) on_frame(stats.frames, stream.size());
  }
  write_imu_until(INT64_MAX, true);
  writer.finish();
  stats.bytes = fs::file_size(out, ec);
  return stats;
}

}  // namespace vkvio::io
