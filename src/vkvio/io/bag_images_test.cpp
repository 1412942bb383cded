// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/bag_images.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/io/jpeg_encode.hpp"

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

TEST(BagImages, JpegRoundTripsAndDamagedJpegIsAnErrorNamingWhere) {
  // A grey ramp as RGB, through our encoder and our decoder (both report libjpeg's errors).
  const int width = 32, height = 16;
  std::vector<uint8_t> rgb;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) rgb.insert(rgb.end(), 3, static_cast<uint8_t>(x * 8));
  RosCompressedImageMessage m;
  m.format = "jpeg";
  const std::vector<uint8_t> jpeg = encode_jpeg_rgb(width, height, rgb, 95);
  m.data = jpeg;
  const Image16 decoded = decode_compressed_image(m, "bag: /cam0");
  ASSERT_EQ(decoded.width(), width);
  ASSERT_EQ(decoded.height(), height);
  for (int x = 0; x < width; ++x) EXPECT_LE(std::abs((decoded(x, 8) >> 8) - x * 8), 4) << "x " << x;
  // The JPEG signature, then a marker libjpeg does not know: its error, not an exit of the program.
  const std::vector<uint8_t> damaged = {0xFF, 0xD8, 0xFF, 0x01, 0x00, 0x04, 0x00, 0x00, 0xFF, 0xD9};
  m.data = damaged;
  try {
    (void)decode_compressed_image(m, "bag: /cam0");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bag: /cam0: cannot decode JPEG: ", 0), 0u) << e.what();
    EXPECT_GT(std::string(e.what()).size(), std::string("bag: /cam0: cannot decode JPEG: ").size()) << e.what();
  }
}

}  // namespace
}  // namespace vkvio::io
