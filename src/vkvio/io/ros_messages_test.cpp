// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/ros_messages.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

/// Writes fields as a serializer of either format would (CDR: aligned from after the 4-byte header).
class Writer {
 public:
  explicit Writer(RosWireFormat format) : format_(format) {
    if (format_ == RosWireFormat::Cdr) bytes_ = {0x00, 0x01, 0x00, 0x00};
  }
  template <typename T>
  Writer& put(T value) {
    if (format_ == RosWireFormat::Cdr) {
      while ((bytes_.size() - 4) % sizeof(T) != 0)
        bytes_.push_back(0xEE);  // padding must be skipped, whatever it holds
    }
    const auto* p = reinterpret_cast<const uint8_t*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  Writer& str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + (format_ == RosWireFormat::Cdr ? 1 : 0)));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    if (format_ == RosWireFormat::Cdr) bytes_.push_back(0);
    return *this;
  }
  Writer& header(uint32_t sec, uint32_t nsec, const std::string& frame) {
    if (format_ == RosWireFormat::Ros1) put<uint32_t>(7);  // seq
    put<uint32_t>(sec).put<uint32_t>(nsec);
    return str(frame);
  }
  std::vector<uint8_t> bytes_;

 private:
  RosWireFormat format_;
};

class RosMessages : public ::testing::TestWithParam<RosWireFormat> {};

TEST_P(RosMessages, ImuFieldsAfterOrientationAndCovariances) {
  Writer w(GetParam());
  w.header(12, 345, "imu");  // a 3-char frame id leaves the doubles misaligned without CDR padding
  for (int i = 0; i < 4 + 9; ++i) w.put<double>(-1.0);
  w.put<double>(0.1).put<double>(0.2).put<double>(0.3);
  for (int i = 0; i < 9; ++i) w.put<double>(-1.0);
  w.put<double>(9.7).put<double>(-0.5).put<double>(1e-3);
  for (int i = 0; i < 9; ++i) w.put<double>(-1.0);
  const RosImuMessage m = decode_ros_imu(w.bytes_, GetParam(), "m");
  EXPECT_EQ(m.header_t_ns, 12'000'000'345);
  EXPECT_EQ(m.gyro_rad_s, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(m.accel_m_s2, Eigen::Vector3d(9.7, -0.5, 1e-3));
}

TEST_P(RosMessages, ImageFieldsAndDataView) {
  Writer w(GetParam());
  w.header(1, 2, "cam0").put<uint32_t>(2).put<uint32_t>(3).str("mono8").put<uint8_t>(0).put<uint32_t>(3);
  w.put<uint32_t>(6);
  for (uint8_t v = 1; v <= 6; ++v) w.put<uint8_t>(v);
  const RosImageMessage m = decode_ros_image(w.bytes_, GetParam(), "m");
  EXPECT_EQ(m.header_t_ns, 1'000'000'002);
  EXPECT_EQ(m.height, 2u);
  EXPECT_EQ(m.width, 3u);
  EXPECT_EQ(m.encoding, "mono8");
  ASSERT_EQ(m.data.size(), 6u);
  EXPECT_EQ(m.data[5], 6);
}

TEST_P(RosMessages, CutOffMessageNamesTheField) {
  Writer w(GetParam());
  w.header(1, 2, "cam0").put<uint32_t>(2);
  try {
    (void)decode_ros_image(w.bytes_, GetParam(), "bag: /cam0 message");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bag: /cam0 message: message ends early: width needs 4 bytes"),
              std::string::npos)
        << e.what();
  }
}

TEST_P(RosMessages, DataShorterThanStepTimesHeightIsAnError) {
  Writer w(GetParam());
  w.header(1, 2, "c").put<uint32_t>(2).put<uint32_t>(3).str("mono8").put<uint8_t>(0).put<uint32_t>(3).put<uint32_t>(5);
  for (int i = 0; i < 5; ++i) w.put<uint8_t>(0);
  EXPECT_THROW((void)decode_ros_image(w.bytes_, GetParam(), "m"), Error);
}

INSTANTIATE_TEST_SUITE_P(BothFormats, RosMessages, ::testing::Values(RosWireFormat::Ros1, RosWireFormat::Cdr),
                         [](const ::testing::TestParamInfo<RosWireFormat>& param_info) {
                           return std::string(param_info.param == RosWireFormat::Ros1 ? "Ros1" : "Cdr");
                         });

TEST(RosMessages, BigEndianCdrIsRefused) {
  const std::vector<uint8_t> bytes = {0x00, 0x00, 0x00, 0x00, 0, 0, 0, 1, 0, 0, 0, 0};
  EXPECT_THROW((void)decode_ros_header_stamp_ns(bytes, RosWireFormat::Cdr, "m"), Error);
}

TEST(RosMessages, KindsInBothSpellings) {
  EXPECT_EQ(ros_message_kind("sensor_msgs/Image"), RosMessageKind::Image);
  EXPECT_EQ(ros_message_kind("sensor_msgs/msg/CompressedImage"), RosMessageKind::CompressedImage);
  EXPECT_EQ(ros_message_kind("sensor_msgs/msg/Imu"), RosMessageKind::Imu);
  EXPECT_EQ(ros_message_kind("std_msgs/String"), RosMessageKind::Other);
}

}  // namespace
}  // namespace vkvio::io
