// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_checks.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::io {

namespace {
/// The dataset's name for a camera ("cam1", "image_01", a bag topic), "camera N" where it has none.
std::string camera_name(const DatasetInfo& info, std::size_t cam) {
  return cam < info.camera_names.size() ? info.camera_names[cam] : fmt::format("camera {}", cam);
}
/// " (cam1)" after "camera 1" where the dataset names its cameras.
std::string camera_name_suffix(const DatasetInfo& info, std::size_t cam) {
  return cam < info.camera_names.size() ? fmt::format(" ({})", info.camera_names[cam]) : std::string();
}
}  // namespace

namespace {

// Cameras of VIO rigs run at 1-200 Hz; frames 1 ms apart are µs (or ms) read as ns.
constexpr int64_t kMinFrameStepNs = 1'000'000;
// IMUs run at 100 Hz-8 kHz; steps below 10 µs are µs or ms read as ns.
constexpr int64_t kMinImuStepNs = 10'000;
// An IMU slower than 20 Hz cannot carry a pose between frames.
constexpr int64_t kMaxImuStepNs = 50'000'000;
// IMU gaps worth a word: the backend bridges them with its gap model, but vision then carries the pose.
constexpr int64_t kReportedImuGapNs = 500'000'000;
// The median accelerometer magnitude of a recording is gravity give or take the platform's motion.
constexpr double kMinMedianAccelM_s2 = 4.0;
constexpr double kMaxMedianAccelM_s2 = 20.0;
// Handheld and drone rigs turn at up to a few rad/s; a median above this is deg/s.
constexpr double kMaxMedianGyroRad_s = 20.0;
// A calibration rate this far from the measured one scales the IMU noise wrongly.
constexpr double kMaxRateRatio = 1.5;

std::string span_text(int64_t first_ns, int64_t last_ns) {
  return fmt::format("t_ns [{}, {}] ({:.3f} s)", first_ns, last_ns, ns_to_s(last_ns - first_ns));
}

std::string file_or(const std::filesystem::path& path, std::string_view fallback) {
  return path.empty() ? std::string(fallback) : path.string();
}

}  // namespace

void check_against_calibration(const DatasetReader& reader, const camera::Calibration& calibration,
                               std::string_view calibration_name, InputFindings& out) {
  const DatasetInfo& info = reader.info();
  if (info.num_cameras != calibration.num_cameras()) {
    out.error(fmt::format("dataset {} has {} camera{}, calibration {} has {}", info.root.string(), info.num_cameras,
                          info.num_cameras == 1 ? "" : "s", calibration_name, calibration.num_cameras()));
    return;
  }
  for (std::size_t cam = 0; cam < info.num_cameras && cam < calibration.resolution.size(); ++cam) {
    const Eigen::Vector2i& expected = calibration.resolution[cam];
    if (expected.x() == 0 && expected.y() == 0) continue;
    const Eigen::Vector2i& found = info.resolution[cam];
    if (found != expected) {
      const std::filesystem::path image = reader.image_path(0, cam);
      out.error(fmt::format("{}: image of camera {}{} is {}x{} but calibration {} has resolution {}x{} for it",
                            image.empty() ? info.root.string() : image.string(), cam, camera_name_suffix(info, cam),
                            found.x(), found.y(), calibration_name, expected.x(), expected.y()));
    }
  }
}

void check_against_calibration(const DatasetReader& reader, const camera::Calibration& calibration,
                               std::string_view calibration_name) {
  InputFindings findings;
  check_against_calibration(reader, calibration, calibration_name, findings);
  const std::vector<std::string> errors = findings.errors();
  if (!errors.empty()) throw Error(errors.front());
}

void check_all_image_sizes(const DatasetReader& reader) {
  const DatasetInfo& info = reader.info();
  for (std::size_t index = 0; index < info.num_frames; ++index) {
    for (std::size_t cam = 0; cam < info.num_cameras; ++cam) {
      const std::filesystem::path path = reader.image_path(index, cam);
      if (path.empty()) return;  // a reader that cannot name its files cannot be checked this way
      const PngSize size = read_png_size(path);
      check_frame_image_size({size.width, size.height}, path, info.resolution[cam], camera_name(info, cam));
    }
  }
}

int64_t median_step_ns(const std::vector<int64_t>& t_ns) {
  if (t_ns.size() < 2) return 0;
  std::vector<int64_t> steps(t_ns.size() - 1);
  for (std::size_t i = 1; i < t_ns.size(); ++i) steps[i - 1] = t_ns[i] - t_ns[i - 1];
  const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  return *mid;
}

ImuCoveredFrames check_imu_coverage(const DatasetReader& reader, InputFindings& out) {
  const DatasetInfo& info = reader.info();
  const std::vector<int64_t>& frames = reader.frame_timestamps_ns();
  const std::vector<ImuSample>& imu = reader.imu();
  const std::string frame_file = file_or(info.frame_list_path, info.root.string());
  ImuCoveredFrames covered;
  if (frames.empty()) return covered;
  if (imu.empty()) {
    out.error(fmt::format("{}: the dataset has no IMU (no imu0/data.csv), and visual-inertial odometry needs one",
                          info.root.string()));
    return covered;
  }
  const std::string imu_file = file_or(info.imu_path, "the IMU");
  const int64_t f0 = frames.front(), f1 = frames.back(), i0 = imu.front().t_ns, i1 = imu.back().t_ns;
  const std::string spans = fmt::format("IMU {} vs frames {} of {}", span_text(i0, i1), span_text(f0, f1), frame_file);
  if (i1 < f0 || i0 > f1) {
    const bool before = i1 < f0;
    out.error(
        fmt::format("{}: the IMU lies wholly {} the images ({:.3f} s {} them; a clock offset?): {}; no frame can "
                    "be run",
                    imu_file, before ? "before" : "after", ns_to_s(before ? f0 - i1 : i0 - f1),
                    before ? "before" : "after", spans));
    return covered;
  }
  // A frame needs IMU up to its time; the first one also the sample at or before it (gravity).
  covered.first = static_cast<std::size_t>(std::lower_bound(frames.begin(), frames.end(), i0) - frames.begin());
  covered.end = static_cast<std::size_t>(std::upper_bound(frames.begin(), frames.end(), i1) - frames.begin());
  if (covered.size() < 2) {
    out.error(fmt::format("{}: only {} frame{} inside the IMU's span: {}; nothing to run", imu_file, covered.size(),
                          covered.size() == 1 ? " lies" : "s lie", spans));
    return covered;
  }
  if (covered.first > 0) {
    out.warning(
        fmt::format("{}: the IMU starts {:.3f} s after the first frame: the first {} frame{} (before t_ns {}) "
                    "have no IMU and are skipped; the run starts at frame {} (t_ns {})",
                    imu_file, ns_to_s(i0 - f0), covered.first, covered.first == 1 ? "" : "s", i0, covered.first,
                    frames[covered.first]));
  }
  if (covered.end < frames.size()) {
    const std::size_t n = frames.size() - covered.end;
    out.warning(
        fmt::format("{}: the IMU ends {:.3f} s before the last frame: the last {} frame{} (after t_ns {}) have "
                    "no IMU and are not run; the run ends at frame {} (t_ns {})",
                    imu_file, ns_to_s(f1 - i1), n, n == 1 ? "" : "s", i1, covered.end - 1, frames[covered.end - 1]));
  }
  // Gaps inside the frames that are run.
  std::size_t gaps = 0;
  int64_t largest_gap_ns = 0, largest_gap_at_ns = 0;
  for (std::size_t k = 1; k < imu.size(); ++k) {
    const int64_t gap = imu[k].t_ns - imu[k - 1].t_ns;
    if (gap <= kReportedImuGapNs || imu[k].t_ns < frames[covered.first] || imu[k - 1].t_ns > frames[covered.end - 1]) {
      continue;
    }
    ++gaps;
    if (gap > largest_gap_ns) {
      largest_gap_ns = gap;
      largest_gap_at_ns = imu[k - 1].t_ns;
    }
  }
  if (gaps > 0) {
    out.warning(fmt::format(
        "{}: {} gap{} longer than {:.1f} s within the frames (largest {:.3f} s after t_ns {}): the "
        "backend bridges them loosely and vision alone carries the pose there",
        imu_file, gaps, gaps == 1 ? "" : "s", ns_to_s(kReportedImuGapNs), ns_to_s(largest_gap_ns), largest_gap_at_ns));
  }
  return covered;
}

void check_imu_units(const DatasetReader& reader, InputFindings& out) {
  const std::vector<ImuSample>& imu = reader.imu();
  const std::vector<int64_t>& frames = reader.frame_timestamps_ns();
  if (imu.empty() || frames.empty()) return;
  std::vector<double> accel, gyro;
  for (const ImuSample& s : imu) {
    if (s.t_ns < frames.front() || s.t_ns > frames.back()) continue;
    accel.push_back(s.accel_m_s2.norm());
    gyro.push_back(s.gyro_rad_s.norm());
  }
  if (accel.empty()) return;  // no overlap: check_imu_coverage reports it
  const auto median = [](std::vector<double>& v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  const double accel_m_s2 = median(accel), gyro_rad_s = median(gyro);
  const std::string imu_file = file_or(reader.info().imu_path, "the IMU");
  // Gravity alone is 9.81 m/s²; a platform's own acceleration rarely doubles or cancels it for long.
  if (accel_m_s2 < kMinMedianAccelM_s2 || accel_m_s2 > kMaxMedianAccelM_s2) {
    out.forcible_error(
        fmt::format("{}: the accelerometer reads {:.3f} m/s² (median magnitude within the frames), gravity "
                    "is 9.81: {} (columns 5-7 must be m/s²)",
                    imu_file, accel_m_s2, accel_m_s2 < 2.0 && accel_m_s2 > 0.5 ? "in g?" : "wrong units or columns?"));
  }
  if (gyro_rad_s > kMaxMedianGyroRad_s) {
    out.forcible_error(
        fmt::format("{}: the gyro reads {:.1f} rad/s (median magnitude within the frames): in deg/s? "
                    "(columns 2-4 must be rad/s)",
                    imu_file, gyro_rad_s));
  }
}

void check_sensor_rates(const DatasetReader& reader, const camera::Calibration& calibration,
                        std::string_view calibration_name, InputFindings& out, bool check_imu) {
  const DatasetInfo& info = reader.info();
  const std::vector<int64_t>& frames = reader.frame_timestamps_ns();
  const std::string frame_file = file_or(info.frame_list_path, info.root.string());
  const int64_t frame_step = median_step_ns(frames);
  if (frame_step > 0 && frame_step < kMinFrameStepNs) {
    out.error(
        fmt::format("{}: frames are {} ns apart (median), {:.0f} Hz: the timestamps are not nanoseconds "
                    "(microseconds? they must be integer ns)",
                    frame_file, frame_step, 1e9 / static_cast<double>(frame_step)));
  }
  const auto& gt = reader.ground_truth();
  if (!gt.empty() && !frames.empty() && (gt.back().t_ns < frames.front() || gt.front().t_ns > frames.back())) {
    out.warning(fmt::format("{}: the ground truth {} does not overlap the frames {}: no ATE/RTE can be computed",
                            file_or(info.ground_truth_path, "ground truth"), span_text(gt.front().t_ns, gt.back().t_ns),
                            span_text(frames.front(), frames.back())));
  }
  const std::vector<ImuSample>& imu = reader.imu();
  if (!check_imu || imu.size() < 2) return;
  std::vector<int64_t> imu_t(imu.size());
  for (std::size_t k = 0; k < imu.size(); ++k) imu_t[k] = imu[k].t_ns;
  const int64_t imu_step = median_step_ns(imu_t);
  const double imu_rate_hz = 1e9 / static_cast<double>(imu_step);
  const std::string imu_file = file_or(info.imu_path, "the IMU");
  if (imu_step < kMinImuStepNs) {
    out.error(
        fmt::format("{}: samples are {} ns apart (median), {:.0f} Hz: the timestamps are not nanoseconds "
                    "(microseconds? they must be integer ns)",
                    imu_file, imu_step, imu_rate_hz));
  } else if (imu_step > kMaxImuStepNs) {
    out.forcible_error(
        fmt::format("{}: samples are {:.3f} s apart (median), {:.1f} Hz: too slow to carry the pose "
                    "between frames (VIO needs ≥ 20 Hz, typically 200 Hz)",
                    imu_file, ns_to_s(imu_step), imu_rate_hz));
  } else {
    const double calib_rate_hz = calibration.imu.imu_update_rate_hz;
    if (calib_rate_hz > 0 &&
        (imu_rate_hz > calib_rate_hz * kMaxRateRatio || imu_rate_hz * kMaxRateRatio < calib_rate_hz)) {
      out.warning(
          fmt::format("{}: value0.imu_update_rate = {} Hz but {} is sampled at {:.1f} Hz: the IMU noise is "
                      "discretised with the calibration's rate",
                      calibration_name, calib_rate_hz, imu_file, imu_rate_hz));
    }
  }
}

}  // namespace vkvio::io
