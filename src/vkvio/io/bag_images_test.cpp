// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/bag_images.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

RosImageMessage image(const std::string& encoding, uint32_t width, uint32_t step, const std::vector<uint8_t>& data,
                      bool big_endian = false) {
  RosImageMessage m;
  m.width = width;
  m.height = static_cast<uint32_t>(data.size() / step);
  m.encoding = encoding;
  m.step_bytes = step;
  m.is_bigendian = big_endian;
  m.data = data;
  return m;
}

TEST(BagImages, Mono8IsShiftedAndRowPaddingSkipped) {
  const std::vector<uint8_t> data = {1, 2, 99, 3, 4, 99};  // step 3 for width 2
  const Image16 out = decode_raw_image(image("mono8", 2, 3, data), "m");
  EXPECT_EQ(out(0, 0), 1 << 8);
  EXPECT_EQ(out(1, 1), 4 << 8);
}

TEST(BagImages, Mono16InBothByteOrders) {
  const std::vector<uint8_t> data = {0x34, 0x12};
  EXPECT_EQ(decode_raw_image(image("mono16", 1, 2, data), "m")(0, 0), 0x1234);
  EXPECT_EQ(decode_raw_image(image("16UC1", 1, 2, data, true), "m")(0, 0), 0x3412);
}

TEST(BagImages, ColourIsLumaWithOpenCvWeights) {
  // Pure red, green and blue: 0.299, 0.587, 0.114 of 255 rounded = 76, 150, 29.
  const std::vector<uint8_t> rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255};
  const Image16 a = decode_raw_image(image("rgb8", 3, 9, rgb), "m");
  EXPECT_EQ(a(0, 0), 76 << 8);
  EXPECT_EQ(a(1, 0), 150 << 8);
  EXPECT_EQ(a(2, 0), 29 << 8);
  const std::vector<uint8_t> bgra = {255, 0, 0, 7};  // blue
  EXPECT_EQ(decode_raw_image(image("bgra8", 1, 4, bgra), "m")(0, 0), 29 << 8);
}

TEST(BagImages, UnhandledEncodingAndShortStepAreErrors) {
  const std::vector<uint8_t> data(4, 0);
  EXPECT_THROW((void)decode_raw_image(image("bayer_rggb8", 2, 2, data), "m"), Error);
  EXPECT_THROW((void)decode_raw_image(image("rgb8", 2, 4, data), "m"), Error);
}

TEST(BagImages, CompressedThatIsNeitherPngNorJpegIsAnError) {
  const std::vector<uint8_t> data = {'G', 'I', 'F', '8', '9', 'a', 0, 0};
  RosCompressedImageMessage m;
  m.format = "gif";
  m.data = data;
  try {
    (void)decode_compressed_image(m, "bag: /cam0");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "bag: /cam0: compressed image format 'gif' is not handled (its data is neither PNG nor JPEG)");
  }
}

}  // namespace
}  // namespace vkvio::io
