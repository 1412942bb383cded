// SPDX-License-Identifier: BSD-3-Clause
// `vkvio simulate`'s options: every bad number and every fault that cannot apply is an error
// naming the option, the value and the allowed range, before anything is rendered or written.
// On 9cb03b6 a fault naming a camera the rig lacks, negative and NaN values ran, and
// sequence.json recorded faults that were never applied.
#include "vkvio/sim/simulation_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "test_data.hpp"
#include "test_rigs.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"

namespace vkvio::sim {
namespace {

namespace fs = std::filesystem;

using test::contains;
using test::error_of;

TEST(SimulationChecks, BadNumbersNameTheOptionAndTheRange) {
  const auto message = [](const std::function<void(SimulationOptions&)>& edit) {
    SimulationOptions o;
    edit(o);
    return error_of([&] { check_simulation_values(o); });
  };
  EXPECT_EQ(message([](SimulationOptions&) {}), "(no error)");
  EXPECT_EQ(message([](SimulationOptions& o) { o.procedural.duration_s = -5; }),
            "--duration -5: expected seconds in (0, 3600]");
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.procedural.duration_s = NAN; }), "--duration nan"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.pixel_noise = -2; }),
                       "--noise -2: expected grey levels in [0, 255]"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.faults.timestamp_jitter_ms = NAN; }), "--jitter nan"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.faults.time_offset_ms = INFINITY; }), "--time-offset inf"));
  EXPECT_TRUE(
      contains(message([](SimulationOptions& o) { o.camera_rate_hz = 0; }), "--cam-rate 0: expected Hz in (0, 1000]"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.gyro_noise_density = -3; }),
                       "--gyro-noise -3: expected -1 (the calibration's) or a density"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.quality.supersample = 0; }), "--ss 0"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.procedural.still_s = 30; }), "--still 30"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.t_end_s = -2; }), "--t-end -2"));
  EXPECT_TRUE(contains(message([](SimulationOptions& o) { o.max_frames = -1; }), "--max-frames -1"));
}

TEST(SimulationChecks, FaultsThatCannotApplyAreErrors) {
  const SimulationWindow window{2, 40, 1.95, 2.05};
  const auto message = [&](const std::function<void(Faults&)>& edit) {
    Faults f;
    edit(f);
    return error_of([&] { check_faults_apply(f, window); });
  };
  EXPECT_EQ(message([](Faults&) {}), "(no error)");
  EXPECT_EQ(message([](Faults& f) { f.black.push_back(CameraFrames::parse("3:1", "--black")); }),
            "--black: camera 3 is not in the rig (it has cameras 0..1; --cams renumbers them from 0)");
  EXPECT_TRUE(contains(message([](Faults& f) { f.saturated.push_back(CameraFrames::parse("1:40-", "--saturate")); }),
                       "--saturate '40-': frame 40 is beyond the window's 40 frames (0..39)"));
  EXPECT_TRUE(contains(message([](Faults& f) { f.dropped_frames = FrameSelection::parse("99", "--drop-frames"); }),
                       "--drop-frames '99'"));
  EXPECT_TRUE(contains(message([](Faults& f) { f.blind.push_back(BlindCamera::parse("2:0.5", "--blind")); }),
                       "--blind: camera 2 is not in the rig"));
  EXPECT_TRUE(contains(message([](Faults& f) { f.blind.push_back(BlindCamera::parse("0:9", "--blind")); }),
                       "9 s is after the window's last frame (1.950 s after the first)"));
  EXPECT_TRUE(contains(message([](Faults& f) { f.imu_gaps.push_back(TimeSpan::parse("5:1", "--imu-gap")); }),
                       "--imu-gap 5:1: 5 s is after the IMU's last sample"));
}

TEST(SimulationChecks, SimulateRefusesAFaultOnAMissingCameraBeforeWritingAnything) {
  const fs::path dir = test::make_temp_dir("sim_checks");
  io::save_calibration_json(test::pinhole_rig(2, 128, 96), dir / "calib.json");
  SimulationOptions o;
  o.out_dir = dir / "out";
  o.calibration = dir / "calib.json";
  o.scene = fs::path(VKVIO_SOURCE_DIR) / "data" / "scenes" / "room.json";
  o.procedural.duration_s = 4.0;
  o.procedural.still_s = 1.0;
  o.procedural.ramp_s = 0.5;
  o.max_frames = 3;
  o.faults.black.push_back(CameraFrames::parse("5:0", "--black"));
  const std::string message = error_of([&] { simulate(o); });
  EXPECT_TRUE(contains(message, "--black: camera 5 is not in the rig")) << message;
  EXPECT_FALSE(fs::exists(o.out_dir / "sequence.json"));
  EXPECT_FALSE(fs::exists(o.out_dir / "mav0"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vkvio::sim
