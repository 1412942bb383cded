// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/frame_stream.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

/// A reader with generated frames that counts decodes and can fail at one index.
class CountingReader final : public DatasetReader {
 public:
  explicit CountingReader(std::size_t num_frames, std::size_t failing_frame = SIZE_MAX)
      : failing_frame_(failing_frame) {
    for (std::size_t i = 0; i < num_frames; ++i) t_ns_.push_back(static_cast<int64_t>(i) * 1000);
    info_.num_frames = num_frames;
    info_.num_cameras = 1;
  }
  const DatasetInfo& info() const override { return info_; }
  const std::vector<int64_t>& frame_timestamps_ns() const override { return t_ns_; }
  FrameSet load_frame(std::size_t index) const override {
    ++decoded;
    // Slow even frames finish after the odd ones decoded beside them: out of order.
    if (index % 2 == 0 && even_frame_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(even_frame_ms));
    if (index == failing_frame_) throw make_error("frame{}.png: cannot decode PNG", index);
    FrameSet frame;
    frame.t_ns = t_ns_.at(index);
    frame.frame_index = index;
    frame.images.emplace_back(4, 4, static_cast<uint16_t>(index));
    return frame;
  }
  const std::vector<ImuSample>& imu() const override { return imu_; }
  const std::vector<GroundTruthPose>& ground_truth() const override { return gt_; }

  mutable std::atomic<std::size_t> decoded{0};
  int even_frame_ms = 0;

 private:
  std::size_t failing_frame_;
  DatasetInfo info_;
  std::vector<int64_t> t_ns_;
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthPose> gt_;
};

TEST(FrameStream, YieldsEveryFrameInOrderThenEnds) {
  const CountingReader reader(50);
  FrameStream stream(reader, {.capacity = 3});
  EXPECT_EQ(stream.size(), 50u);
  for (std::size_t i = 0; i < 50; ++i) {
    const std::optional<FrameSet> frame = stream.next();
    ASSERT_TRUE(frame.has_value()) << "frame " << i;
    EXPECT_EQ(frame->frame_index, i);
    EXPECT_EQ(frame->t_ns, static_cast<int64_t>(i) * 1000);
    EXPECT_EQ(frame->images[0](3, 3), i);
  }
  EXPECT_FALSE(stream.next().has_value());
  EXPECT_FALSE(stream.next().has_value());
}

TEST(FrameStream, HonoursFirstFrameAndMaxFrames) {
  const CountingReader reader(20);
  FrameStream stream(reader, {.capacity = 2, .first_frame = 5, .max_frames = 4});
  std::vector<std::size_t> indices;
  while (auto frame = stream.next()) indices.push_back(frame->frame_index);
  EXPECT_EQ(indices, (std::vector<std::size_t>{5, 6, 7, 8}));
  FrameStream past_end(reader, {.first_frame = 30});
  EXPECT_FALSE(past_end.next().has_value());
}

TEST(FrameStream, DecodesAtMostCapacityAhead) {
  const CountingReader reader(100);
  FrameStream stream(reader, {.capacity = 4});
  ASSERT_TRUE(stream.next().has_value());
  // Give the thread time to fill the queue; it must then block, not decode the whole sequence.
  for (int i = 0; i < 500 && reader.decoded < 5; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // 1 taken + 4 queued; the thread waits for space before decoding the next one.
  EXPECT_EQ(reader.decoded.load(), 5u);
}

TEST(FrameStream, RethrowsADecodeErrorAfterTheFramesBeforeIt) {
  const CountingReader reader(10, 3);
  FrameStream stream(reader, {.capacity = 8});
  for (std::size_t i = 0; i < 3; ++i) ASSERT_EQ(stream.next()->frame_index, i);
  EXPECT_CONTAINS(error_text([&] { (void)stream.next(); }), "frame3.png: cannot decode PNG");
  EXPECT_FALSE(stream.next().has_value());
}

TEST(FrameStream, DestroyingAnUnfinishedStreamDoesNotHang) {
  const CountingReader reader(1000);
  {
    FrameStream stream(reader, {.capacity = 2});
    ASSERT_TRUE(stream.next().has_value());
  }
  EXPECT_LT(reader.decoded.load(), 10u);
}

TEST(FrameStream, SeveralThreadsFinishingOutOfOrderStillYieldInOrder) {
  CountingReader reader(40);
  reader.even_frame_ms = 3;
  FrameStream stream(reader, {.capacity = 6, .decode_threads = 3});
  EXPECT_EQ(stream.decode_threads(), 3u);
  for (std::size_t i = 0; i < 40; ++i) {
    const std::optional<FrameSet> frame = stream.next();
    ASSERT_TRUE(frame.has_value()) << "frame " << i;
    EXPECT_EQ(frame->frame_index, i);
    EXPECT_EQ(frame->images[0](0, 0), i);
  }
  EXPECT_FALSE(stream.next().has_value());
  EXPECT_EQ(reader.decoded.load(), 40u);
}

TEST(FrameStream, SeveralThreadsHoldAtMostCapacityFrames) {
  const CountingReader reader(100);
  FrameStream stream(reader, {.capacity = 4, .decode_threads = 4});
  ASSERT_TRUE(stream.next().has_value());
  for (int i = 0; i < 500 && reader.decoded < 5; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(reader.decoded.load(), 5u);  // 1 taken + 4 held, however many threads
}

TEST(FrameStream, SeveralThreadsRethrowAnErrorAfterEveryFrameBeforeItAndStop) {
  // Frame 4 fails slowly (even frames are slow), so frames after it finish first: the stream still
  // yields 0..3, then the error, then nothing, and decodes no more than `capacity` frames past it.
  CountingReader reader(200, 4);
  reader.even_frame_ms = 5;
  FrameStream stream(reader, {.capacity = 5, .decode_threads = 3});
  for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(stream.next()->frame_index, i);
  EXPECT_CONTAINS(error_text([&] { (void)stream.next(); }), "frame4.png: cannot decode PNG");
  EXPECT_FALSE(stream.next().has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_LE(reader.decoded.load(), 4u + 5u);
}

TEST(FrameStream, MoreThreadsThanFramesAreNotStarted) {
  const CountingReader reader(2);
  FrameStream stream(reader, {.capacity = 8, .decode_threads = 4});
  EXPECT_EQ(stream.decode_threads(), 2u);
  EXPECT_EQ(stream.next()->frame_index, 0u);
  EXPECT_EQ(stream.next()->frame_index, 1u);
  EXPECT_FALSE(stream.next().has_value());
}

TEST(FrameStream, PropagatesACorruptPngOfARealLayout) {
  const fs::path root = vkvio::test::make_temp_dir("frame_stream");
  write_asl_dataset(root, {.num_frames = 6});
  const fs::path bad = root / "mav0" / "cam1" / "data" / fmt::format("{}.png", frame_t_ns(4));
  write_text(bad, "\x89PNG\r\n\x1a\n but then nothing");
  const auto reader = open_dataset(root);
  FrameStream stream(*reader);
  for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(stream.next()->t_ns, frame_t_ns(i));
  EXPECT_CONTAINS(error_text([&] { (void)stream.next(); }), bad.string() + ": cannot decode PNG");
  fs::remove_all(root);
}

TEST(FrameStreamRealData, EurocYieldsAllFramesInOrder) {
  const auto reader = open_dataset(vkvio::test::real_euroc_dir());
  FrameStream stream(*reader);
  std::size_t count = 0;
  while (auto frame = stream.next()) {
    ASSERT_EQ(frame->t_ns, reader->frame_timestamps_ns()[count]);
    ASSERT_EQ(frame->images.size(), 2u);
    ASSERT_EQ(frame->images[1].width(), 752);
    ++count;
  }
  EXPECT_EQ(count, 12u);
}

}  // namespace
}  // namespace vkvio::io
