// SPDX-License-Identifier: BSD-3-Clause
// simulate() end to end on a tiny rig: the EuRoC/ASL layout it writes, byte-identical output for
// the same inputs and seed (whatever the thread count), and every fault it can inject.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_data.hpp"
#include "test_rigs.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/png_io.hpp"
#include "vkvio/sim/sequence_files.hpp"
#include "vkvio/sim/simulation.hpp"

namespace vkvio::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(VKVIO_SOURCE_DIR) / "data";

using test::read_text;

class SimulationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::make_temp_dir("sim");
    camera::Calibration calib = test::pinhole_rig(2, 128, 96);
    // Cameras looking along the IMU's z (forward), as pinhole_rig makes them; a real-ish IMU.
    io::save_calibration_json(calib, dir_ / "calib.json");
  }
  void TearDown() override { fs::remove_all(dir_); }

  SimulationOptions options(const std::string& name) const {
    SimulationOptions o;
    o.out_dir = dir_ / name;
    o.calibration = dir_ / "calib.json";
    o.scene = kData / "scenes" / "room.json";
    o.procedural.duration_s = 4.0;
    o.procedural.still_s = 1.0;
    o.procedural.ramp_s = 0.5;
    o.procedural.speed_scale = 2.0;
    o.seed = 3;
    return o;
  }
  /// Capture time of frame k: the first at t0 + pad, then every 50 ms.
  static int64_t nominal_ns(const SimulationOptions& o, int k) {
    return o.procedural.t0_ns + 100'000'000 + int64_t{50'000'000} * k;
  }
  static std::vector<int64_t> stamps(const fs::path& seq, int cam) {
    std::vector<int64_t> t;
    std::istringstream lines(read_text(seq / "mav0" / ("cam" + std::to_string(cam)) / "data.csv"));
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty() && line[0] != '#') t.push_back(std::stoll(line.substr(0, line.find(','))));
    }
    return t;
  }
  static Image8 image(const fs::path& seq, int cam, int64_t t_ns) {
    return io::read_png_u8(seq / "mav0" / ("cam" + std::to_string(cam)) / "data" / (std::to_string(t_ns) + ".png"));
  }
  static double mean(const Image8& im) {
    double s = 0;
    for (uint8_t v : im.pixels()) s += v;
    return s / static_cast<double>(im.size());
  }
  static double gradient_energy(const Image8& im) {
    double s = 0;
    for (int y = 0; y < im.height(); ++y) {
      for (int x = 1; x < im.width(); ++x) s += std::abs(int(im(x, y)) - int(im(x - 1, y)));
    }
    return s;
  }
  fs::path dir_;
};

TEST_F(SimulationTest, WritesAnAslSequenceTheReaderTakes) {
  const SimulationOptions o = options("seq");
  const SimulationReport r = simulate(o);
  EXPECT_EQ(r.frames, 77u);  // 0.1 .. 3.9 s at 20 Hz
  const auto reader = io::open_dataset(o.out_dir);
  EXPECT_EQ(reader->frame_timestamps_ns().size(), 77u);
  EXPECT_EQ(reader->frame_timestamps_ns().front(), nominal_ns(o, 0));
  const FrameSet frame = reader->load_frame(10);
  ASSERT_EQ(frame.images.size(), 2u);
  EXPECT_EQ(frame.images[1].width(), 128);
  const camera::Calibration written = io::load_calibration(o.out_dir / "calib.json");
  EXPECT_EQ(written.num_cameras(), 2u);
  const nlohmann::json seq = nlohmann::json::parse(read_text(o.out_dir / "sequence.json"));
  EXPECT_EQ(seq["trajectory"]["procedural"], "figure8");
  EXPECT_EQ(seq["frames"]["count"], 77);
  EXPECT_EQ(seq["seed"], 3);
  // IMU 200 Hz from 0.1 s before the first frame to 0.1 s after the last, GT with 17 columns.
  const std::vector<ImuSample> imu = read_imu_csv(o.out_dir / "mav0" / "imu0" / "data.csv");
  EXPECT_EQ(imu.front().t_ns, nominal_ns(o, 0) - 100'000'000);
  EXPECT_EQ(imu.size(), 801u);
  const std::string gt = read_text(o.out_dir / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  const std::string first_row = gt.substr(gt.find('\n') + 1, gt.find('\n', gt.find('\n') + 1) - gt.find('\n') - 1);
  EXPECT_EQ(std::count(first_row.begin(), first_row.end(), ','), 16);
  // The images are textured, not blank.
  EXPECT_GT(gradient_energy(frame.images.empty() ? Image8() : image(o.out_dir, 0, nominal_ns(o, 10))), 128 * 96 * 4.0);
}

TEST_F(SimulationTest, SameInputsAndSeedGiveTheSameBytesWhateverTheThreads) {
  SimulationOptions a = options("a"), b = options("b"), c = options("c");
  a.procedural.duration_s = b.procedural.duration_s = c.procedural.duration_s = 2.2;
  a.faults.timestamp_jitter_ms = b.faults.timestamp_jitter_ms = c.faults.timestamp_jitter_ms = 1.0;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    simulate(a);
  }
  simulate(b);
  c.seed = 4;
  simulate(c);
  std::size_t files = 0, differ_with_other_seed = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a.out_dir)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a.out_dir);
    ++files;
    EXPECT_EQ(read_text(entry.path()), read_text(b.out_dir / rel)) << rel;
    if (!fs::exists(c.out_dir / rel) || read_text(entry.path()) != read_text(c.out_dir / rel)) ++differ_with_other_seed;
  }
  EXPECT_GT(files, 80u);
  EXPECT_GT(differ_with_other_seed, 80u);  // the noise, IMU and jitter follow the seed
}

TEST_F(SimulationTest, DroppedFramesAndImagesAreMissingWhereAsked) {
  SimulationOptions o = options("drop");
  o.faults.dropped_frames = FrameSelection::parse("5,20-22", "--drop-frames");
  o.faults.dropped_images.push_back(CameraFrames::parse("1:30", "--drop-image"));
  simulate(o);
  const std::vector<int64_t> t0 = stamps(o.out_dir, 0), t1 = stamps(o.out_dir, 1);
  EXPECT_EQ(t0.size(), 73u);
  EXPECT_EQ(t0, t1);
  EXPECT_EQ(std::count(t0.begin(), t0.end(), nominal_ns(o, 5)), 0);
  EXPECT_EQ(std::count(t0.begin(), t0.end(), nominal_ns(o, 21)), 0);
  EXPECT_EQ(std::count(t0.begin(), t0.end(), nominal_ns(o, 30)), 1);
  const auto png = [&](int cam, int k) {
    return o.out_dir / "mav0" / ("cam" + std::to_string(cam)) / "data" / (std::to_string(nominal_ns(o, k)) + ".png");
  };
  EXPECT_FALSE(fs::exists(png(0, 5)));
  EXPECT_FALSE(fs::exists(png(1, 30)));
  EXPECT_TRUE(fs::exists(png(0, 30)));
  EXPECT_TRUE(fs::exists(png(1, 29)));
}

TEST_F(SimulationTest, BlackSaturatedBlindAndExposureFaultsChangeTheirImagesOnly) {
  SimulationOptions clean = options("clean"), o = options("photometric");
  o.faults.black.push_back(CameraFrames::parse("0:10-11", "--black"));
  o.faults.saturated.push_back(CameraFrames::parse("1:12", "--saturate"));
  o.faults.blind.push_back(BlindCamera::parse("1:3.0", "--blind"));
  o.faults.exposure.push_back(ExposureChange::parse("40-45:0.5", "--exposure"));
  simulate(clean);
  simulate(o);
  const auto frame = [&](int k) { return nominal_ns(o, k); };
  for (int k : {10, 11}) {
    EXPECT_EQ(mean(image(o.out_dir, 0, frame(k))), 0.0);
    EXPECT_EQ(image(o.out_dir, 1, frame(k)), image(clean.out_dir, 1, frame(k)));
  }
  EXPECT_EQ(mean(image(o.out_dir, 1, frame(12))), 255.0);
  EXPECT_EQ(image(o.out_dir, 0, frame(12)), image(clean.out_dir, 0, frame(12)));
  // Exposure: half the light (the noise is the same stream, so the means halve to rounding).
  for (int k : {40, 45}) {
    EXPECT_NEAR(mean(image(o.out_dir, 0, frame(k))), 0.5 * mean(image(clean.out_dir, 0, frame(k))), 1.0);
  }
  EXPECT_EQ(image(o.out_dir, 0, frame(46)), image(clean.out_dir, 0, frame(46)));
  // Blind from 3.0 s after the first frame (frame 60 on): dark and without texture.
  EXPECT_EQ(image(o.out_dir, 1, frame(59)), image(clean.out_dir, 1, frame(59)));
  for (int k : {60, 70}) {
    const Image8 blind = image(o.out_dir, 1, frame(k));
    EXPECT_LT(mean(blind), 10.0);
    EXPECT_LT(gradient_energy(blind), 0.2 * gradient_energy(image(clean.out_dir, 1, frame(k))));
    EXPECT_EQ(image(o.out_dir, 0, frame(k)), image(clean.out_dir, 0, frame(k)));
  }
}

TEST_F(SimulationTest, MotionBlurSmoothsMovingFramesOnly) {
  SimulationOptions clean = options("sharp"), o = options("blur");
  o.faults.motion_blur_ms = 20.0;
  simulate(clean);
  simulate(o);
  // Standing still (frame 5, t = 0.35 s): blur changes nothing but rounding.
  EXPECT_NEAR(gradient_energy(image(o.out_dir, 0, nominal_ns(o, 5))),
              gradient_energy(image(clean.out_dir, 0, nominal_ns(o, 5))),
              0.02 * gradient_energy(image(clean.out_dir, 0, nominal_ns(o, 5))));
  // Moving fast (frame 60): edges smeared.
  EXPECT_LT(gradient_energy(image(o.out_dir, 0, nominal_ns(o, 60))),
            0.85 * gradient_energy(image(clean.out_dir, 0, nominal_ns(o, 60))));
}

TEST_F(SimulationTest, ImuGapsJitterAndTimeOffsetShiftOnlyWhatTheyShould) {
  SimulationOptions o = options("timing");
  o.faults.imu_gaps.push_back(TimeSpan::parse("1.5:0.4", "--imu-gap"));
  o.faults.time_offset_ms = 7.0;
  simulate(o);
  const std::vector<ImuSample> imu = read_imu_csv(o.out_dir / "mav0" / "imu0" / "data.csv");
  const int64_t first_frame = nominal_ns(o, 0);
  std::size_t in_gap = 0;
  for (const ImuSample& s : imu) {
    const double t_s = static_cast<double>(s.t_ns - first_frame) * 1e-9;
    if (t_s >= 1.5 && t_s < 1.9) ++in_gap;
  }
  EXPECT_EQ(in_gap, 0u);
  EXPECT_EQ(imu.size(), 801u - 80u);                       // 0.4 s at 200 Hz
  EXPECT_EQ(imu.front().t_ns, first_frame - 100'000'000);  // the IMU clock is not shifted
  const std::vector<int64_t> t = stamps(o.out_dir, 0);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_EQ(t[k], nominal_ns(o, static_cast<int>(k)) + 7'000'000);

  SimulationOptions j = options("jitter");
  j.faults.timestamp_jitter_ms = 2.0;
  simulate(j);
  const std::vector<int64_t> tj = stamps(j.out_dir, 0);
  double sum_sq = 0;
  for (std::size_t k = 0; k < tj.size(); ++k) {
    if (k > 0) {
      EXPECT_GT(tj[k], tj[k - 1]);
    }
    const double e_ms = static_cast<double>(tj[k] - nominal_ns(j, static_cast<int>(k))) * 1e-6;
    sum_sq += e_ms * e_ms;
  }
  const double sigma_ms = std::sqrt(sum_sq / static_cast<double>(tj.size()));
  EXPECT_GT(sigma_ms, 1.2);
  EXPECT_LT(sigma_ms, 3.0);
  // The images are still the ones at the true capture times: only the stamps moved.
  EXPECT_EQ(image(j.out_dir, 0, tj[20]), image(o.out_dir, 0, t[20]));
}

TEST_F(SimulationTest, BadInputIsAnErrorNamingWhere) {
  SimulationOptions o = options("bad");
  o.cameras = {0, 2};
  try {
    simulate(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera 2 is not in"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FrameSelection::parse("7-3", "--black"), Error);
  EXPECT_THROW(CameraFrames::parse("x:3", "--black"), Error);
  EXPECT_THROW(TimeSpan::parse("1:-2", "--imu-gap"), Error);
  // A trajectory through an object is refused with the object's name.
  std::ofstream(dir_ / "box.json") << R"({"room": {"min": [-5,-5,0], "max": [5,5,4]},
    "boxes": [{"name": "in_the_way", "min": [-0.5,0.0,1.0], "max": [0.5,1.0,2.0]}],
    "paths": {"center": [0, 0.5, 1.4], "radius_m": 0.0}})";
  SimulationOptions inside = options("inside");
  inside.scene = dir_ / "box.json";
  try {
    simulate(inside);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("in_the_way"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ / "broken.json") << R"({"room": {"min": [0,0,0], "max": [1,1]}})";
  try {
    load_scene(dir_ / "broken.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json: \"room.max\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vkvio::sim
