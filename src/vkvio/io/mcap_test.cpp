// SPDX-License-Identifier: BSD-3-Clause
// MCAP: what the writer writes the reader reads back (every compression), the summary and indexes
// point where the specification says (checked here independently of the reader, which does not
// use them), a cut or damaged file is read up to the damage, and a dataset written as MCAP reads
// back bit for bit.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"
#include "vkvio/io/bag_dataset_reader.hpp"
#include "vkvio/io/cdr_writer.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/mcap_dataset_writer.hpp"
#include "vkvio/io/mcap_file.hpp"
#include "vkvio/io/mcap_writer.hpp"
#include "vkvio/io/ros2_schemas.hpp"
#include "vkvio/io/ros_messages.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;
using mcap::Compression;

std::vector<uint8_t> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& path, std::span<const uint8_t> bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

uint64_t u64_at(const std::vector<uint8_t>& b, std::size_t at) {
  uint64_t v = 0;
  std::memcpy(&v, b.data() + at, 8);
  return v;
}

struct Seen {
  std::size_t topic;
  int64_t t_ns;
  std::vector<uint8_t> bytes;
  BagMessageRef ref;
};

std::vector<Seen> scan_all(McapFile& file, BagScanResult* result = nullptr) {
  std::vector<Seen> seen;
  const BagScanResult r =
      file.scan([](std::size_t) { return true; },
                [&](const BagMessage& m) {
                  seen.push_back({m.topic, m.receive_t_ns, {m.bytes.begin(), m.bytes.end()}, m.ref});
                },
                [](uint64_t, uint64_t) {});
  if (result != nullptr) *result = r;
  return seen;
}

/// An Imu message whose gyro x is `i`, so messages can be told apart.
std::vector<uint8_t> imu_message(int64_t t_ns, double i) {
  CdrWriter w;
  w.header(t_ns, "imu0");
  for (int k = 0; k < 4 + 9; ++k) w.put<double>(0.0);
  w.put<double>(i).put<double>(0.0).put<double>(0.0);
  for (int k = 0; k < 9 + 3 + 9; ++k) w.put<double>(0.0);
  return w.take();
}

class Mcap : public ::testing::TestWithParam<Compression> {
 protected:
  fs::path root_ = vkvio::test::make_temp_dir("mcap");
  void TearDown() override { fs::remove_all(root_); }

  /// 40 Imu messages on /imu0 and 40 tiny images on /cam0/image_raw, in chunks of ~1 KiB.
  fs::path write_sample(Compression compression, std::size_t chunk_bytes = 1024) {
    const fs::path path = root_ / "sample.mcap";
    McapWriter writer(path, {compression, chunk_bytes});
    const uint16_t imu_schema =
        writer.add_schema("sensor_msgs/msg/Imu", "ros2msg", ros2msg_schema("sensor_msgs/msg/Imu"));
    const uint16_t image_schema =
        writer.add_schema("sensor_msgs/msg/Image", "ros2msg", ros2msg_schema("sensor_msgs/msg/Image"));
    const uint16_t imu = writer.add_channel("/imu0", "cdr", imu_schema);
    const uint16_t cam = writer.add_channel("/cam0/image_raw", "cdr", image_schema);
    for (int i = 0; i < 40; ++i) {
      const int64_t t_ns = 1'000'000'000 + i * 5'000'000;
      writer.write(imu, t_ns, t_ns, imu_message(t_ns, i));
      CdrWriter image;
      image.header(t_ns, "cam0").put<uint32_t>(1).put<uint32_t>(2).str("mono8").put<uint8_t>(0).put<uint32_t>(2);
      const std::vector<uint8_t> pixels = {static_cast<uint8_t>(i), 7};
      image.octets(pixels);
      writer.write(cam, t_ns + 1, t_ns, image.bytes());
    }
    writer.finish();
    return path;
  }
};

TEST_P(Mcap, ReadsBackEveryMessageInOrder) {
  const fs::path path = write_sample(GetParam());
  McapFile file(path);
  BagScanResult result;
  const std::vector<Seen> seen = scan_all(file, &result);
  EXPECT_TRUE(result.complete) << result.stopped_reason;
  ASSERT_EQ(file.topics().size(), 2u);
  EXPECT_EQ(file.topics()[0].name, "/imu0");
  EXPECT_EQ(file.topics()[0].type, "sensor_msgs/msg/Imu");
  EXPECT_EQ(file.topics()[1].type, "sensor_msgs/msg/Image");
  EXPECT_EQ(file.topic_encoding(1), "cdr");
  ASSERT_EQ(seen.size(), 80u);
  for (int i = 0; i < 40; ++i) {
    const Seen& imu = seen[2 * static_cast<std::size_t>(i)];
    const Seen& image = seen[2 * static_cast<std::size_t>(i) + 1];
    EXPECT_EQ(imu.topic, 0u);
    EXPECT_EQ(imu.t_ns, 1'000'000'000 + i * 5'000'000);
    EXPECT_EQ(image.t_ns, imu.t_ns + 1);
    EXPECT_EQ(decode_ros_imu(imu.bytes, RosWireFormat::Cdr, "m").gyro_rad_s.x(), i);
    const RosImageMessage m = decode_ros_image(image.bytes, RosWireFormat::Cdr, "m");
    EXPECT_EQ(m.data[0], i);
    // read() finds the same bytes again, whichever chunk they are in.
    EXPECT_EQ(file.read(image.ref), image.bytes);
    EXPECT_EQ(file.read(imu.ref), imu.bytes);
  }
}

TEST_P(Mcap, SummaryIndexesAndCrcsPointWhereTheSpecificationSays) {
  const fs::path path = write_sample(GetParam());
  const std::vector<uint8_t> b = read_file(path);
  ASSERT_GT(b.size(), 60u);
  ASSERT_TRUE(std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), b.begin()));
  ASSERT_TRUE(std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), b.end() - 8));
  // Footer: opcode 0x02, length 20, summary start, summary offset start, summary CRC.
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], 0x02);
  ASSERT_EQ(u64_at(b, footer + 1), 20u);
  const uint64_t summary_start = u64_at(b, footer + 9);
  const uint64_t offsets_start = u64_at(b, footer + 17);
  uint32_t summary_crc = 0;
  std::memcpy(&summary_crc, b.data() + footer + 25, 4);
  EXPECT_EQ(mcap::crc32(std::span<const uint8_t>(b).subspan(summary_start, footer + 25 - summary_start)), summary_crc);
  // The Data End record just before the summary holds the CRC of everything before it.
  ASSERT_EQ(b[summary_start - 13], 0x0F);
  uint32_t data_crc = 0;
  std::memcpy(&data_crc, b.data() + summary_start - 4, 4);
  EXPECT_EQ(mcap::crc32(std::span<const uint8_t>(b).first(summary_start - 13)), data_crc);
  // Walk the summary: Schemas, Channels, Statistics, Chunk Indexes; check what the indexes point at.
  std::map<uint8_t, int> count;
  std::size_t pos = summary_start;
  std::size_t chunks = 0;
  while (pos < offsets_start) {
    const uint8_t op = b[pos];
    const uint64_t length = u64_at(b, pos + 1);
    ++count[op];
    const std::size_t c = pos + 9;
    if (op == 0x0B) {
      EXPECT_EQ(u64_at(b, c), 80u);  // message count
    } else if (op == 0x08) {
      const uint64_t chunk_offset = u64_at(b, c + 16);
      EXPECT_EQ(b[chunk_offset], 0x06) << "chunk index " << chunks << " points at a chunk";
      const uint64_t chunk_length = u64_at(b, c + 24);
      EXPECT_EQ(b[chunk_offset + chunk_length], 0x07) << "the chunk's message indexes follow it";
      uint32_t map_bytes = 0;
      std::memcpy(&map_bytes, b.data() + c + 32, 4);
      for (std::size_t e = 0; e < map_bytes; e += 10) {
        EXPECT_EQ(b[u64_at(b, c + 36 + e + 2)], 0x07) << "message index offset";
      }
      ++chunks;
    }
    pos = c + length;
  }
  EXPECT_EQ(pos, offsets_start);
  EXPECT_EQ(count[0x03], 2);
  EXPECT_EQ(count[0x04], 2);
  EXPECT_EQ(count[0x0B], 1);
  EXPECT_GT(chunks, 3u) << "1 KiB chunks: several";
  // Summary Offset records name each group's start.
  for (pos = offsets_start; pos < footer; pos += 9 + u64_at(b, pos + 1)) {
    ASSERT_EQ(b[pos], 0x0E);
    EXPECT_EQ(b[u64_at(b, pos + 10)], b[pos + 9]) << "group starts with its opcode";
  }
}

TEST_P(Mcap, ACutFileIsReadUpToTheCutAndSaysWhere) {
  const fs::path path = write_sample(GetParam());
  const std::vector<uint8_t> whole = read_file(path);
  McapFile complete(path);
  const std::vector<Seen> all = scan_all(complete);
  std::size_t previous = 0;
  for (std::size_t cut = 8; cut < whole.size(); cut += 97) {
    const fs::path cut_path = root_ / "cut.mcap";
    write_file(cut_path, std::span<const uint8_t>(whole).first(cut));
    McapFile file(cut_path);
    BagScanResult result;
    const std::vector<Seen> seen = scan_all(file, &result);
    if (result.complete) {
      EXPECT_EQ(seen.size(), all.size()) << "complete at cut " << cut << ": only once past Data End";
      continue;
    }
    EXPECT_TRUE(text_contains(result.stopped_reason, cut_path.string()));
    EXPECT_TRUE(text_contains(result.stopped_reason, "byte")) << result.stopped_reason;
    ASSERT_LE(seen.size(), all.size());
    EXPECT_GE(seen.size(), previous) << "a longer file never yields fewer messages";
    previous = seen.size();
    for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i].bytes, all[i].bytes);
  }
  EXPECT_GT(previous, 60u) << "most messages survive a cut near the end";
}

TEST_P(Mcap, AFlippedByteStopsTheScanWithAMessageNotACrash) {
  const fs::path path = write_sample(GetParam());
  std::vector<uint8_t> bytes = read_file(path);
  std::size_t stopped = 0;
  for (std::size_t at = 8; at < bytes.size(); at += 31) {
    std::vector<uint8_t> damaged = bytes;
    damaged[at] ^= 0x5A;
    write_file(root_ / "bad.mcap", damaged);
    McapFile file(root_ / "bad.mcap");
    BagScanResult result;
    try {
      (void)scan_all(file, &result);
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      continue;
    }
    if (!result.complete) ++stopped;
  }
  EXPECT_GT(stopped, 10u) << "the chunk CRC catches damage inside chunks";
}

INSTANTIATE_TEST_SUITE_P(Compressions, Mcap, ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const ::testing::TestParamInfo<Compression>& param_info) {
                           return std::string(param_info.param == Compression::None   ? "None"
                                              : param_info.param == Compression::Zstd ? "Zstd"
                                                                                      : "Lz4");
                         });

class McapFiles : public ::testing::Test {
 protected:
  fs::path root_ = vkvio::test::make_temp_dir("mcap_files");
  void TearDown() override { fs::remove_all(root_); }
};

TEST_F(McapFiles, ANonCdrTopicThatIsWantedIsAClearError) {
  const fs::path path = root_ / "json.mcap";
  McapWriter writer(path, {Compression::None});
  const uint16_t schema = writer.add_schema("sensor_msgs/msg/Imu", "jsonschema", "{}");
  const uint16_t channel = writer.add_channel("/imu0", "json", schema);
  const std::string text = "{}";
  writer.write(channel, 1, 1, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
  writer.finish();
  McapFile file(path);
  const std::string error = error_text([&] { (void)scan_all(file); });
  EXPECT_TRUE(text_contains(error, path.string()));
  EXPECT_TRUE(text_contains(error, "/imu0 has message encoding 'json' (expected cdr"));
}

TEST_F(McapFiles, NotAnMcapFileIsAClearError) {
  write_text(root_ / "x.mcap", "#ROSBAG V2.0\n");
  EXPECT_TRUE(text_contains(error_text([&] { McapFile file(root_ / "x.mcap"); }), "not an MCAP file"));
  EXPECT_TRUE(text_contains(error_text([&] { McapFile file(root_ / "missing.mcap"); }), "cannot open MCAP file"));
}

TEST_F(McapFiles, AWriterNotFinishedLeavesNoFile) {
  {
    McapWriter writer(root_ / "half.mcap", {});
    writer.add_schema("std_msgs/msg/Float64", "ros2msg", ros2msg_schema("std_msgs/msg/Float64"));
  }
  EXPECT_TRUE(fs::is_empty(root_));
}

TEST_F(McapFiles, SchemasListEachUsedTypeOnce) {
  const std::string odometry = ros2msg_schema("nav_msgs/msg/Odometry");
  EXPECT_EQ(odometry.rfind("std_msgs/Header header\nstring child_frame_id\n", 0), 0u);
  for (const char* used :
       {"MSG: std_msgs/Header\n", "MSG: builtin_interfaces/Time\n", "MSG: geometry_msgs/Pose\n",
        "MSG: geometry_msgs/Point\n", "MSG: geometry_msgs/Twist\n", "MSG: geometry_msgs/Vector3\n"}) {
    const std::size_t at = odometry.find(used);
    EXPECT_NE(at, std::string::npos) << used;
    EXPECT_EQ(odometry.find(used, at + 1), std::string::npos) << used << " twice";
  }
  EXPECT_NE(odometry.find(std::string(80, '=') + "\nMSG: "), std::string::npos);
  EXPECT_TRUE(text_contains(error_text([] { (void)ros2msg_schema("foo_msgs/msg/Bar"); }), "foo_msgs/msg/Bar"));
}

TEST_F(McapFiles, ADatasetWrittenAsMcapReadsBackBitForBit) {
  write_asl_dataset(root_ / "asl");
  const auto folder = open_dataset(root_ / "asl");
  const McapWriteStats stats = write_mcap_dataset(*folder, root_ / "rec.mcap", {Compression::Zstd, 256});
  EXPECT_EQ(stats.frames, 5u);
  for (const bool in_rosbag2_folder : {false, true}) {
    fs::path path = root_ / "rec.mcap";
    if (in_rosbag2_folder) {
      fs::create_directories(root_ / "bag");
      fs::copy_file(path, root_ / "bag" / "rec_0.mcap");
      write_text(root_ / "bag" / "metadata.yaml",
                 "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n  relative_file_paths:\n"
                 "    - rec_0.mcap\n");
      path = root_ / "bag";
    }
    const auto bag = open_dataset(path);
    EXPECT_EQ(bag->info().camera_names, (std::vector<std::string>{"/cam0/image_raw", "/cam1/image_raw"}));
    ASSERT_EQ(bag->frame_timestamps_ns(), folder->frame_timestamps_ns());
    ASSERT_EQ(bag->imu().size(), folder->imu().size());
    for (std::size_t i = 0; i < bag->imu().size(); ++i) {
      EXPECT_EQ(bag->imu()[i].t_ns, folder->imu()[i].t_ns);
      EXPECT_EQ(bag->imu()[i].gyro_rad_s, folder->imu()[i].gyro_rad_s);
      EXPECT_EQ(bag->imu()[i].accel_m_s2, folder->imu()[i].accel_m_s2);
    }
    for (std::size_t f = 0; f < 5; ++f) {
      const FrameSet a = folder->load_frame(f);
      const FrameSet b = bag->load_frame(f);
      for (std::size_t cam = 0; cam < 2; ++cam) EXPECT_EQ(a.images[cam], b.images[cam]);
    }
  }
  EXPECT_TRUE(
      text_contains(error_text([&] { (void)write_mcap_dataset(*folder, root_ / "rec.mcap", {}); }), "already exists"));
}

}  // namespace
}  // namespace vkvio::io
