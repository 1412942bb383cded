// SPDX-License-Identifier: BSD-3-Clause
// The Frontend contract (frontend.hpp), one suite over both frontends: the CPU one always, the
// Vulkan one where a device exists (lavapipe in CI). Each case states a rule of the contract on
// the real EuRoC frames of data/ and checks it the same way for either frontend.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_rigs.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cpu/cpu_frontend.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"
#include "vkvio/frontend/rig_geometry.hpp"
#include "vkvio/io/png_io.hpp"
#if VKVIO_WITH_VULKAN
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#include "vkvio/gpu/gpu_test_support.hpp"
#endif

namespace vkvio::frontend {
namespace {

struct CpuKind {
  static constexpr const char* kName = "cpu";
  static std::unique_ptr<Frontend> make(const FrontendConfig& config, const camera::Calibration& calib) {
    return std::make_unique<cpu::CpuFrontend>(config, calib);
  }
  static std::string why_not_here() { return ""; }
};

#if VKVIO_WITH_VULKAN
struct VulkanKind {
  static constexpr const char* kName = "vulkan";
  static std::unique_ptr<Frontend> make(const FrontendConfig& config, const camera::Calibration& calib) {
    return std::make_unique<vulkan::VulkanFrontend>(config, calib, gpu::test::test_context_options());
  }
  static std::string why_not_here() { return gpu::test::why_no_vulkan_device(); }
};
using FrontendKinds = ::testing::Types<CpuKind, VulkanKind>;
#else
using FrontendKinds = ::testing::Types<CpuKind>;
#endif

/// Frame `index` (0..11) of the EuRoC excerpt, both cameras.
FrameSet euroc_frame(std::size_t index) {
  FrameSet frames;
  frames.frame_index = index;
  frames.t_ns = 1'000'000'000 + static_cast<int64_t>(index) * 50'000'000;
  for (int cam = 0; cam < 2; ++cam) {
    const std::filesystem::path dir = test::real_euroc_dir() / "mav0" / ("cam" + std::to_string(cam)) / "data";
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".png") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    frames.images.push_back(io::read_png_as_u16(files.at(index)));
  }
  return frames;
}

template <typename Kind>
class FrontendContract : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = Kind::why_not_here();
    if (!why.empty()) GTEST_SKIP() << why;
  }
  std::unique_ptr<Frontend> make(const FrontendConfig& config = {}) { return Kind::make(config, calib_); }
  const camera::Calibration calib_ = test::euroc_ds_calibration();
};
struct KindName {
  template <typename Kind>
  static std::string GetName(int) {
    return Kind::kName;
  }
};
TYPED_TEST_SUITE(FrontendContract, FrontendKinds, KindName);

std::string error_of(Frontend& frontend, const FrameSet& frames) {
  try {
    frontend.process(frames);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TYPED_TEST(FrontendContract, NamesItsKindAndDeviceAndIsWhatTheFactoryBuilds) {
  const auto frontend = this->make();
  EXPECT_EQ(frontend->name(), TypeParam::kName);
  EXPECT_FALSE(frontend->device_name().empty());
  EXPECT_EQ(make_frontend(TypeParam::kName, FrontendConfig{}, this->calib_)->name(), TypeParam::kName);
}

TYPED_TEST(FrontendContract, ImagesOfAnotherResolutionThanTheCalibrationThrowNamingBoth) {
  const auto frontend = this->make();
  FrameSet frames;
  frames.frame_index = 3;
  frames.images = {Image16(640, 480, 100), Image16(640, 480, 100)};
  const std::string error = error_of(*frontend, frames);
  EXPECT_NE(error.find("frame 3"), std::string::npos) << error;
  EXPECT_NE(error.find("640x480"), std::string::npos) << error;
  EXPECT_NE(error.find("752x480"), std::string::npos) << error;
}

TYPED_TEST(FrontendContract, ImagesThatChangeSizeWithinTheSequenceThrow) {
  camera::Calibration calib = this->calib_;
  calib.resolution.clear();  // not given: the first frame sets the size
  const auto frontend = TypeParam::make(FrontendConfig{}, calib);
  FrameSet frames = euroc_frame(0);
  frontend->process(frames);
  frames.frame_index = 1;
  frames.t_ns += 50'000'000;
  frames.images[1] = Image16(376, 240, 100);
  const std::string error = error_of(*frontend, frames);
  EXPECT_NE(error.find("camera 1 image is 376x240, the sequence started with 752x480"), std::string::npos) << error;
}

TYPED_TEST(FrontendContract, AWrongNumberOfImagesThrows) {
  const auto frontend = this->make();
  FrameSet frames = euroc_frame(0);
  frames.images.pop_back();
  EXPECT_NE(error_of(*frontend, frames).find("1 images for a calibration of 2 cameras"), std::string::npos);
}

TYPED_TEST(FrontendContract, AMissingImageSkipsTheFrameAndTrackingResumesFromTheLastCompleteOne) {
  const auto with_gap = this->make();
  const auto without = this->make();
  with_gap->process(euroc_frame(0));
  without->process(euroc_frame(0));
  FrameSet incomplete = euroc_frame(1);
  incomplete.images[1] = Image16();
  const FrameObservations skipped = with_gap->process(incomplete);
  EXPECT_EQ(skipped.frame_index, 1u);
  EXPECT_EQ(skipped.t_ns, incomplete.t_ns);
  ASSERT_EQ(skipped.cams.size(), 2u);
  EXPECT_TRUE(skipped.cams[0].empty() && skipped.cams[1].empty());
  // The next frame is tracked from frame 0, as if frame 1 had never come.
  const FrameObservations a = with_gap->process(euroc_frame(2));
  const FrameObservations b = without->process(euroc_frame(2));
  ASSERT_EQ(a.cams.size(), b.cams.size());
  for (std::size_t cam = 0; cam < a.cams.size(); ++cam) {
    ASSERT_EQ(a.cams[cam].size(), b.cams[cam].size()) << cam;
    for (std::size_t i = 0; i < a.cams[cam].size(); ++i) {
      EXPECT_EQ(a.cams[cam][i].id, b.cams[cam][i].id);
      EXPECT_EQ(a.cams[cam][i].px, b.cams[cam][i].px);
    }
  }
}

TYPED_TEST(FrontendContract, OutputHasTheFramesTimeAndAscendingIdsAndPassesTheCam0Filter) {
  FrontendConfig config;
  const auto frontend = this->make(config);
  const RigGeometry rig(this->calib_);
  std::size_t stereo_points = 0;
  for (std::size_t f = 0; f < 4; ++f) {
    const FrameSet frames = euroc_frame(f);
    const FrameObservations out = frontend->process(frames);
    EXPECT_EQ(out.t_ns, frames.t_ns);
    EXPECT_EQ(out.frame_index, frames.frame_index);
    ASSERT_EQ(out.cams.size(), 2u);
    for (const auto& cam : out.cams) {
      for (std::size_t i = 1; i < cam.size(); ++i) ASSERT_LT(cam[i - 1].id, cam[i].id);
    }
    // Camera 1's points with a cam0 twin lie on its epipolar line (the filter both frontends run).
    for (const Keypoint& kp : out.cams[1]) {
      const Keypoint* in_cam0 = find_by_id(out.cams[0], kp.id);
      if (in_cam0 == nullptr) continue;
      ++stereo_points;
      const std::optional<float> error = rig.epipolar_error(in_cam0->px, 1, kp.px);
      ASSERT_TRUE(error.has_value());
      EXPECT_LE(*error, config.epipolar_error) << "id " << kp.id;
    }
  }
  EXPECT_GT(stereo_points, 100u);
}

TYPED_TEST(FrontendContract, TheDepthGuessSetsTheMatchingDepthAndInvalidOnesAreIgnored) {
  FrontendConfig config;
  config.matching_guess = MatchingGuess::ReprojectAverageDepth;
  const auto plain = this->make(config);
  const auto ignored = this->make(config);
  const auto near = this->make(config);
  ignored->set_depth_guess_m(std::numeric_limits<double>::quiet_NaN());
  ignored->set_depth_guess_m(-1.0);
  ignored->set_depth_guess_m(0.0);
  // 5 cm: the reprojected guesses fall ~1000 px away, outside cam1, so no cam0 point is matched.
  near->set_depth_guess_m(0.05);
  const FrameSet frames = euroc_frame(0);
  const FrameObservations a = plain->process(frames);
  const FrameObservations b = ignored->process(frames);
  const FrameObservations c = near->process(frames);
  ASSERT_EQ(a.cams[1].size(), b.cams[1].size());
  for (std::size_t i = 0; i < a.cams[1].size(); ++i) EXPECT_EQ(a.cams[1][i].id, b.cams[1][i].id);
  const auto matched = [](const FrameObservations& obs) {
    std::size_t n = 0;
    for (const Keypoint& kp : obs.cams[1]) n += find_by_id(obs.cams[0], kp.id) != nullptr ? 1 : 0;
    return n;
  };
  EXPECT_GT(matched(a), 50u);
  EXPECT_LT(matched(c), matched(a) / 10);
}

}  // namespace
}  // namespace vkvio::frontend
