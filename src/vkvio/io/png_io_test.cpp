// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/png_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

namespace fs = std::filesystem;

Image8 gradient8(int width, int height) {
  Image8 image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image(x, y) = static_cast<uint8_t>((x * 7 + y * 13) % 256);
  return image;
}

using test::error_of;

class PngIo : public ::testing::Test {
 protected:
  fs::path dir_ = test::make_temp_dir("png_io");
  void TearDown() override { fs::remove_all(dir_); }
};

TEST_F(PngIo, EightBitGreyRoundTripsAndShiftsToSixteenBits) {
  const Image8 original = gradient8(37, 19);  // odd sizes: no row padding assumptions
  write_png(dir_ / "grey8.png", original);
  EXPECT_EQ(read_png_u8(dir_ / "grey8.png"), original);
  const Image16 wide = read_png_as_u16(dir_ / "grey8.png");
  ASSERT_EQ(wide.width(), 37);
  ASSERT_EQ(wide.height(), 19);
  for (int y = 0; y < 19; ++y)
    for (int x = 0; x < 37; ++x) ASSERT_EQ(wide(x, y), original(x, y) << 8) << "at " << x << "," << y;
  const PngSize size = read_png_size(dir_ / "grey8.png");
  EXPECT_EQ(size.width, 37);
  EXPECT_EQ(size.height, 19);
}

TEST_F(PngIo, FastEncodingRoundTripsTheSamePixelsInAnotherFile) {
  // A noisy image, where the encodings differ in bytes (a smooth gradient could come out alike).
  Image8 original(97, 61);
  uint32_t state = 12345;
  for (int y = 0; y < 61; ++y)
    for (int x = 0; x < 97; ++x) {
      state = state * 1664525u + 1013904223u;
      original(x, y) = static_cast<uint8_t>((x * 3 + y) / 2 + static_cast<int>(state >> 28));
    }
  write_png(dir_ / "small.png", original);
  write_png(dir_ / "fast.png", original, PngEncoding::fast);
  EXPECT_EQ(read_png_u8(dir_ / "fast.png"), original);
  EXPECT_EQ(read_png_u8(dir_ / "small.png"), original);
  EXPECT_NE(fs::file_size(dir_ / "fast.png"), fs::file_size(dir_ / "small.png"));
}

TEST_F(PngIo, SixteenBitGreyIsCopiedUnchanged) {
  Image16 original(23, 11);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 23; ++x) original(x, y) = static_cast<uint16_t>(x * 2851 + y * 97 + 1);  // uses both bytes
  write_png_u16(dir_ / "grey16.png", original);
  EXPECT_EQ(read_png_as_u16(dir_ / "grey16.png"), original);
  const Image8 high = read_png_u8(dir_ / "grey16.png");
  EXPECT_EQ(high(5, 3), original(5, 3) >> 8);
}

TEST_F(PngIo, RgbKeepsTheFirstChannel) {
  const int width = 9, height = 4;
  std::vector<uint8_t> rgb(static_cast<std::size_t>(width * height * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 5);
  write_png_rgb(dir_ / "rgb.png", width, height, rgb);
  const Image16 image = read_png_as_u16(dir_ / "rgb.png");
  ASSERT_EQ(image.width(), width);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      ASSERT_EQ(image(x, y), rgb[static_cast<std::size_t>((y * width + x) * 3)] << 8) << "at " << x << "," << y;
}

TEST_F(PngIo, RgbBufferOfWrongSizeIsRejected) {
  const std::string text = error_of([&] { write_png_rgb(dir_ / "bad.png", 4, 4, std::vector<uint8_t>(10)); });
  EXPECT_NE(text.find("bad.png"), std::string::npos) << text;
  EXPECT_NE(text.find("expected 3 x 4 x 4 = 48"), std::string::npos) << text;
}

TEST_F(PngIo, MissingFileIsNamed) {
  const std::string text = error_of([&] { (void)read_png_as_u16(dir_ / "absent.png"); });
  EXPECT_NE(text.find("absent.png: image file not found"), std::string::npos) << text;
}

TEST_F(PngIo, NonPngFileIsNamed) {
  std::ofstream(dir_ / "text.png") << "this is not a png file at all";
  const std::string text = error_of([&] { (void)read_png_as_u16(dir_ / "text.png"); });
  EXPECT_NE(text.find("text.png: not a PNG file"), std::string::npos) << text;
}

TEST_F(PngIo, TruncatedFileIsNamed) {
  write_png(dir_ / "full.png", gradient8(64, 64));
  std::string bytes;
  {
    std::ifstream in(dir_ / "full.png", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir_ / "cut.png", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  const std::string text = error_of([&] { (void)read_png_as_u16(dir_ / "cut.png"); });
  EXPECT_NE(text.find("cut.png: cannot decode PNG"), std::string::npos) << text;
}

TEST_F(PngIo, UnwritablePathIsNamed) {
  const std::string text = error_of([&] { write_png(dir_ / "no_such_dir" / "x.png", gradient8(2, 2)); });
  EXPECT_NE(text.find("x.png: cannot open for writing"), std::string::npos) << text;
}

TEST(PngIoRealData, EurocFrameIs752x480EightBit) {
  const fs::path path = test::real_euroc_dir() / "mav0/cam0/data/1403715274312143104.png";
  const Image16 image = read_png_as_u16(path);
  EXPECT_EQ(image.width(), 752);
  EXPECT_EQ(image.height(), 480);
  for (const uint16_t value : image.pixels()) ASSERT_EQ(value & 0xff, 0);  // 8-bit source: low byte empty
}

}  // namespace
}  // namespace vkvio::io
