// SPDX-License-Identifier: BSD-3-Clause
// End-to-end checks of `vkvio eval` and `vkvio report` through the real executable, and of the
// independent numpy computation tools/eval_check.py against it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "run_command.hpp"
#include "test_data.hpp"
#include "vkvio/eval/python_tool.hpp"
#include "vkvio/eval/run_directory.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::eval {
namespace {

struct CommandResult {
  int status = -1;
  std::string output;
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Runs a shell command, capturing stdout and stderr together.
CommandResult run_command(const std::string& command) {
  const auto [status, output] = test::run_capture(command);
  return {status, output};
}

bool python_has_numpy_and_matplotlib() {
  return run_command(quoted(python_interpreter()) + " -c 'import numpy, matplotlib'").status == 0;
}

#define VKVIO_REQUIRE_PYTHON()                                                                          \
  do {                                                                                                  \
    if (!python_has_numpy_and_matplotlib()) {                                                           \
      GTEST_SKIP() << python_interpreter() << " cannot import numpy and matplotlib (set VKVIO_PYTHON)"; \
    }                                                                                                   \
  } while (false)

constexpr int64_t kT0Ns = 1'403'715'274'312'143'104LL;  // an epoch-sized start, as EuRoC
constexpr int64_t kFrameNs = 50'000'000;

/// A smooth 3-D path sampled at 20 Hz with a 300 ms hole at 40 % of it (exercises the gap rule).
std::vector<io::StampedPose> ground_truth(std::size_t n) {
  std::vector<io::StampedPose> poses;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 2 * n / 5 && i < 2 * n / 5 + 6) continue;
    const double s = 0.03 * static_cast<double>(i);
    poses.push_back({kT0Ns + static_cast<int64_t>(i) * kFrameNs,
                     SE3d(SO3d::exp(Eigen::Vector3d(0.2 * std::sin(s), 0.1 * std::cos(0.7 * s), 0.5 * s)),
                          Eigen::Vector3d(3 * std::cos(s), 2 * std::sin(s), 1 + 0.4 * std::sin(2 * s)))});
  }
  return poses;
}

/// The ground truth seen by an estimator in another world frame, slightly scaled, with noise and
/// random-walk drift, at times 17 ms after the GT samples (so GT must be interpolated).
std::vector<io::StampedPose> estimate_of(const std::vector<io::StampedPose>& gt, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  const SE3d T_est_gt(SO3d::exp(Eigen::Vector3d(0.1, -0.2, 1.1)), Eigen::Vector3d(-4, 2, 0.5));
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();
  std::vector<io::StampedPose> est;
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    drift += Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * 0.2;
    const SE3d& T = gt[i].T_world_body;
    const Eigen::Vector3d p = 1.02 * T.translation() + drift + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const SO3d R = T.so3() * SO3d::exp(Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    est.push_back({gt[i].t_ns + 17'000'000, T_est_gt * SE3d(R, p)});
  }
  return est;
}

/// A run directory as `vkvio run` writes it (docs/file_formats.md), with plausible timings:
/// the CPU frontend slower and jittery in detection, the Vulkan one fast and flat.
void write_run_dir(const std::filesystem::path& dir, const std::string& dataset, const std::string& frontend,
                   int64_t pixels_per_frame, std::size_t n, unsigned seed) {
  const auto gt = ground_truth(n);
  RunData data;
  data.ground_truth = gt;
  data.trajectory = estimate_of(gt, seed);

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double mpix = static_cast<double>(pixels_per_frame) / 1e6;
  const bool cpu = frontend == "cpu";
  for (std::size_t i = 0; i < data.trajectory.size(); ++i) {
    FrameRecord f;
    f.t_ns = data.trajectory[i].t_ns;
    const double wave = std::sin(0.02 * static_cast<double>(i));
    f.pyramid_ms = (cpu ? 0.6 : 0.05) * mpix + 0.02 * u(rng);
    f.tracking_ms = (cpu ? 1.2 : 0.12) * mpix + 0.05 * u(rng);
    f.detection_ms = cpu ? (3.0 + 1.5 * wave + 0.8 * u(rng)) * mpix : 0.15 * mpix + 0.02 * u(rng);
    f.matching_ms = (cpu ? 0.7 : 0.08) * mpix + 0.05 * u(rng);
    f.frontend_ms = f.pyramid_ms + f.tracking_ms + f.detection_ms + f.matching_ms + (cpu ? 0.05 : 0.1);
    f.backend_ms = 1.5 + u(rng) + (i % 5 == 0 ? 1.0 : 0.0);
    f.e2e_ms = f.frontend_ms + f.backend_ms + 0.1;
    f.tracked_points = 150 + static_cast<int64_t>(20 * u(rng));
    f.landmarks = 400;
    f.keyframe = i % 5 == 0;
    data.frames.push_back(f);
    data.wall_time_s += f.frontend_ms * 1e-3;  // frontend hidden behind the backend: roughly FE-bound
  }
  data.summary.dataset = dataset;
  data.summary.frontend = frontend;
  data.summary.device = cpu ? "test CPU" : "test GPU";
  data.summary.pixels_per_frame = pixels_per_frame;
  const RunSummary written = write_run_directory(dir, data);
  ASSERT_TRUE(written.ate_rmse_m.has_value());
}

class Tools : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = test::make_temp_dir("eval_tools");
  void TearDown() override {
    // Kept for a look when something failed, or when VKVIO_KEEP_TEST_OUTPUT is set.
    if (!HasFailure() && std::getenv("VKVIO_KEEP_TEST_OUTPUT") == nullptr) std::filesystem::remove_all(dir_);
  }
};

TEST_F(Tools, NumpyCheckAgreesWithVkvioEval) {
  VKVIO_REQUIRE_PYTHON();
  const auto gt = ground_truth(800);
  const auto est = estimate_of(gt, 3);
  io::write_trajectory(dir_ / "est.txt", est, io::TrajectoryFormat::Tum);
  io::write_trajectory(dir_ / "gt.csv", gt, io::TrajectoryFormat::Euroc);
  const std::string files = quoted((dir_ / "est.txt").string()) + " " + quoted((dir_ / "gt.csv").string());
  const std::string check = quoted(python_interpreter()) + " " + quoted((tools_dir() / "eval_check.py").string());

  for (const std::string align : {"se3", "sim3", "none"}) {
    for (const std::string delta : {"6", "1"}) {
      SCOPED_TRACE(align + " delta " + delta);
      const std::string flags = " --align " + align + " --rte-delta " + delta;
      const CommandResult ours = run_command(quoted(VKVIO_APP_PATH) + " eval " + files + flags + " --json");
      const CommandResult numpy = run_command(check + " " + files + flags);
      ASSERT_EQ(ours.status, 0) << ours.output;
      ASSERT_EQ(numpy.status, 0) << numpy.output;
      const auto a = nlohmann::json::parse(ours.output);
      const auto b = nlohmann::json::parse(numpy.output);
      EXPECT_EQ(a["n"], b["n"]);
      EXPECT_EQ(a["n_rte"], b["n_rte"]);
      EXPECT_GT(a["n"].get<int>(), 700);  // most poses associate; the GT hole removes a few
      EXPECT_LT(a["n"].get<int>(), 799);
      for (const char* key : {"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m", "rte_rmse_m", "rte_mean_m",
                              "rte_median_m", "rte_max_m"}) {
        EXPECT_NEAR(a[key].get<double>(), b[key].get<double>(), 1e-6) << key;  // metres
      }
      EXPECT_NEAR(a["scale"].get<double>(), b["scale"].get<double>(), 1e-9);
    }
  }
}

TEST_F(Tools, EvalAcceptsAEurocDatasetFolderAsGroundTruth) {
  const auto gt = ground_truth(200);
  std::filesystem::create_directories(dir_ / "seq/mav0/state_groundtruth_estimate0");
  io::write_trajectory(dir_ / "seq/mav0/state_groundtruth_estimate0/data.csv", gt, io::TrajectoryFormat::Euroc);
  io::write_trajectory(dir_ / "est.txt", gt, io::TrajectoryFormat::Tum);
  const CommandResult r = run_command(quoted(VKVIO_APP_PATH) + " eval " + quoted((dir_ / "est.txt").string()) + " " +
                                      quoted((dir_ / "seq").string()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("rmse 0.0000 m"), std::string::npos) << r.output;
}

TEST_F(Tools, EvalReportsBadInputOnOneLine) {
  std::ofstream(dir_ / "bad.txt") << "1 2 3\n";
  const CommandResult r = run_command(quoted(VKVIO_APP_PATH) + " eval " + quoted((dir_ / "bad.txt").string()) + " " +
                                      quoted((dir_ / "bad.txt").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("error: " + (dir_ / "bad.txt").string() + ":1: cannot detect the trajectory format"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

bool is_nonempty_png(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> magic{};
  in.read(magic.data(), magic.size());
  return in && magic[1] == 'P' && magic[2] == 'N' && magic[3] == 'G' && std::filesystem::file_size(path) > 10'000;
}

TEST_F(Tools, ReportWritesFiguresAndHtml) {
  VKVIO_REQUIRE_PYTHON();
  // Two sequences of different resolution, each with the CPU and the Vulkan frontend.
  write_run_dir(dir_ / "runs/v101_cpu", "V1_01", "cpu", 2 * 752 * 480, 400, 1);
  write_run_dir(dir_ / "runs/v101_vk", "V1_01", "vulkan", 2 * 752 * 480, 400, 2);
  write_run_dir(dir_ / "runs/big_cpu", "MGO02", "cpu", 4 * 640 * 480, 300, 3);
  write_run_dir(dir_ / "runs/big_vk", "MGO02", "vulkan", 4 * 640 * 480, 300, 4);
  std::string dirs;
  for (const char* d : {"big_cpu", "big_vk", "v101_cpu", "v101_vk"}) dirs += " " + quoted((dir_ / "runs" / d).string());
  const auto out = dir_ / "report";
  const CommandResult r = run_command(quoted(VKVIO_APP_PATH) + " report" + dirs + " --out " + quoted(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;

  for (const char* png : {"stages.png", "timing.png", "frontend_V1_01_cpu.png", "frontend_V1_01_vulkan.png",
                          "frontend_MGO02_cpu.png", "trajectory_V1_01_cpu.png", "trajectory_MGO02_vulkan.png"}) {
    EXPECT_TRUE(is_nonempty_png(out / png)) << png;
  }
  std::ifstream in(out / "report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<img src='stages.png'"), std::string::npos);
  EXPECT_NE(html.find("<img src='trajectory_V1_01_vulkan.png'"), std::string::npos);
  EXPECT_NE(html.find("<td class='l'>MGO02</td><td class='l'>vulkan</td>"), std::string::npos);
  // The fixture's Vulkan frontend is ~9× faster than its CPU one: a speedup column is filled in.
  EXPECT_NE(html.find("×</td>"), std::string::npos);
  // ATE and RTE to 0.1 mm (on 9cb03b6 the report rounded them to 1 mm).
  const RunSummary v101 = read_run_summary(dir_ / "runs" / "v101_vk" / "summary.json");
  EXPECT_NE(html.find(fmt::format("<td class=''>{:.4f}</td><td class=''>{:.4f}</td>", v101.ate_rmse_m.value(),
                                  v101.rte_rmse_m.value())),
            std::string::npos)
      << html;

  // The same runs as a text table, and a run folder as both EST and GT of `vkvio eval`.
  const CommandResult table =
      run_command(quoted(VKVIO_APP_PATH) + " table" + dirs + " --out " + quoted((dir_ / "table").string()));
  ASSERT_EQ(table.status, 0) << table.output;
  EXPECT_EQ(std::count(table.output.begin(), table.output.end(), '\n'), 5) << table.output;  // header + 4 runs
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "table" / "bench.json"));
  const std::string run = quoted((dir_ / "runs" / "v101_vk").string());
  const CommandResult eval = run_command(quoted(VKVIO_APP_PATH) + " eval " + run + " " + run + " --json");
  ASSERT_EQ(eval.status, 0) << eval.output;
  EXPECT_NEAR(nlohmann::json::parse(eval.output)["ate_rmse_m"].get<double>(),
              read_run_summary(dir_ / "runs" / "v101_vk" / "summary.json").ate_rmse_m.value(), 1e-12);
}

TEST_F(Tools, ReportRejectsAFolderThatIsNotARun) {
  std::filesystem::create_directories(dir_ / "empty");
  const CommandResult r = run_command(quoted(VKVIO_APP_PATH) + " report " + quoted((dir_ / "empty").string()) +
                                      " --out " + quoted((dir_ / "out").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("not a run directory (no summary.json"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace vkvio::eval
