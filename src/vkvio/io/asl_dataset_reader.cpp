// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/asl_dataset_reader.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "vkvio/core/error.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/png_io.hpp"
#include "vkvio/io/text_table.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

std::size_t count_cameras(const fs::path& mav0) {
  std::size_t n = 0;
  while (is_directory_noexcept(mav0 / fmt::format("cam{}", n))) ++n;
  return n;
}

}  // namespace

fs::path find_mav0(const fs::path& root) {
  if (is_directory_noexcept(root / "mav0")) return root / "mav0";
  // "…/mav0/" has an empty filename(); its parent_path() is "…/mav0".
  const fs::path folder = root.filename().empty() ? root.parent_path() : root;
  if (folder.filename() == "mav0" && is_directory_noexcept(folder)) return folder;
  return {};
}

DatasetFormat detect_asl_flavour(const fs::path& mav0) {
  const bool has_state_gt = is_directory_noexcept(mav0 / "state_groundtruth_estimate0");
  if (has_state_gt) return DatasetFormat::Euroc;  // also multi-camera EuRoC-layout data (semisynth)
  if (is_directory_noexcept(mav0 / "gt") || count_cameras(mav0) > 2) return DatasetFormat::Msd;
  if (is_directory_noexcept(mav0 / "mocap0")) return DatasetFormat::TumVi;
  return DatasetFormat::Euroc;
}

AslDatasetReader::AslDatasetReader(const fs::path& root, DatasetFormat format) {
  mav0_ = find_mav0(root);
  if (mav0_.empty()) {
    throw make_error("{}: not an ASL/EuRoC dataset: no mav0/ folder (expected {}/mav0/cam0/data.csv)", root.string(),
                     root.string());
  }
  info_.format = format == DatasetFormat::Auto ? detect_asl_flavour(mav0_) : format;
  info_.root = root;
  info_.num_cameras = count_cameras(mav0_);
  if (info_.num_cameras == 0)
    throw make_error("{}: folder cam0 not found (expected mav0/cam0/data.csv)", mav0_.string());
  for (std::size_t cam = 0; cam < info_.num_cameras; ++cam) {
    info_.camera_names.push_back(fmt::format("cam{}", cam));
    const fs::path dir = mav0_ / info_.camera_names.back() / "data";
    if (!is_directory_noexcept(dir)) throw make_error("{}: image folder not found", dir.string());
    image_dirs_.push_back(dir);
  }
  read_frame_list();
  read_imu();
  read_ground_truth();
}

void AslDatasetReader::read_frame_list() {
  info_.frame_list_path = mav0_ / "cam0" / "data.csv";
  std::size_t previous_line = 0;
  int64_t previous_t_ns = 0;
  std::size_t listed = 0;
  for_each_line(info_.frame_list_path, ',', [&](const TextLine& line) {
    line.require_fields(2, "timestamp [ns], filename");
    const int64_t t_ns = line.as_timestamp_ns(0);
    check_strictly_increasing(line, "frame", t_ns, previous_t_ns, previous_line);
    previous_t_ns = t_ns;
    previous_line = line.line_number;
    const std::string filename(line.fields[1]);
    if (filename.empty()) line.fail("empty image file name");
    ++listed;
    // Basalt loads every camera's image by cam0's file name and skips the frame when any is missing.
    for (const fs::path& dir : image_dirs_) {
      if (!is_file_noexcept(dir / filename)) {
        if (info_.num_dropped_frames++ == 0) info_.first_dropped_image = dir / filename;
        return;
      }
    }
    frame_t_ns_.push_back(t_ns);
    filenames_.push_back(filename);
  });
  if (listed == 0) throw make_error("{}: lists no frames", info_.frame_list_path.string());
  if (frame_t_ns_.empty()) {
    throw make_error("{}: none of its {} frames has an image in every camera (first missing: {})",
                     info_.frame_list_path.string(), listed, info_.first_dropped_image.string());
  }
  info_.num_frames = frame_t_ns_.size();
  for (std::size_t cam = 0; cam < info_.num_cameras; ++cam) {
    const PngSize size = read_png_size(image_path(0, cam));
    info_.resolution.emplace_back(size.width, size.height);
  }
}

void AslDatasetReader::read_imu() {
  const fs::path path = mav0_ / "imu0" / "data.csv";
  if (!is_file_noexcept(path)) return;  // vision-only recordings have no imu0
  info_.imu_path = path;
  std::size_t previous_line = 0;
  int64_t previous_t_ns = 0;
  for_each_line(path, ',', [&](const TextLine& line) {
    line.require_fields(7, "timestamp [ns], w_x, w_y, w_z [rad/s], a_x, a_y, a_z [m/s^2]");
    ImuSample sample;
    sample.t_ns = line.as_timestamp_ns(0);
    check_strictly_increasing(line, "IMU", sample.t_ns, previous_t_ns, previous_line);
    previous_t_ns = sample.t_ns;
    previous_line = line.line_number;
    sample.gyro_rad_s = {line.as_double(1), line.as_double(2), line.as_double(3)};
    sample.accel_m_s2 = {line.as_double(4), line.as_double(5), line.as_double(6)};
    imu_.push_back(sample);
  });
  if (imu_.empty()) throw make_error("{}: has no IMU samples", path.string());
}

void AslDatasetReader::read_ground_truth() {
  // Basalt's order of preference.
  for (const char* folder : {"state_groundtruth_estimate0", "gt", "mocap0"}) {
    const fs::path path = mav0_ / folder / "data.csv";
    if (!is_file_noexcept(path)) continue;
    info_.ground_truth_path = path;
    std::size_t previous_line = 0;
    int64_t previous_t_ns = 0;
    for_each_line(path, ',', [&](const TextLine& line) {
      const std::size_t n = line.fields.size();
      if (n != 8 && n < 17) {
        line.fail(
            fmt::format("has {} fields, expected 8 (timestamp, p xyz, q wxyz) or at least 17 (… v xyz, "
                        "b_w xyz, b_a xyz)",
                        n));
      }
      if (info_.ground_truth_columns == 0) info_.ground_truth_columns = n;
      if (n != info_.ground_truth_columns) {
        line.fail(fmt::format("has {} fields but the first line has {}", n, info_.ground_truth_columns));
      }
      GroundTruthPose pose;
      pose.t_ns = line.as_timestamp_ns(0);
      check_strictly_increasing(line, "ground-truth", pose.t_ns, previous_t_ns, previous_line);
      previous_t_ns = pose.t_ns;
      previous_line = line.line_number;
      const Eigen::Vector3d p(line.as_double(1), line.as_double(2), line.as_double(3));
      const Eigen::Quaterniond q(line.as_double(4), line.as_double(5), line.as_double(6), line.as_double(7));
      // A norm far from 1 means wrong columns, not rounding (files carry ~10 digits).
      if (std::abs(q.norm() - 1.0) > 1e-2) {
        line.fail(fmt::format("quaternion (w x y z) = ({} {} {} {}) has norm {:.4f}, expected 1", q.w(), q.x(), q.y(),
                              q.z(), q.norm()));
      }
      pose.T_world_imu = SE3d(q, p);
      ground_truth_.push_back(pose);
    });
    if (ground_truth_.empty()) throw make_error("{}: has no ground-truth poses", path.string());
    return;
  }
}

fs::path AslDatasetReader::image_path(std::size_t index, std::size_t camera) const {
  VKVIO_ENSURE(index < filenames_.size() && camera < image_dirs_.size(), "frame {} of {}, camera {} of {}", index,
               filenames_.size(), camera, image_dirs_.size());
  return image_dirs_[camera] / filenames_[index];
}

FrameSet AslDatasetReader::load_frame(std::size_t index) const {
  VKVIO_ENSURE(index < frame_t_ns_.size(), "frame {} of {}", index, frame_t_ns_.size());
  FrameSet frame;
  frame.t_ns = frame_t_ns_[index];
  frame.frame_index = index;
  frame.images.resize(info_.num_cameras);
  const auto decode = [&](std::size_t cam) {
    const fs::path path = image_path(index, cam);
    frame.images[cam] = read_png_as_u16(path);
    check_frame_image_size({frame.images[cam].width(), frame.images[cam].height()}, path, info_.resolution[cam],
                           info_.camera_names[cam]);
  };
  // Cameras are decoded in parallel: PNG decoding is the cost of a multi-camera frame.
  if (info_.num_cameras == 1) {
    decode(0);
  } else {
    tbb::parallel_for(std::size_t{0}, info_.num_cameras, decode);
  }
  return frame;
}

}  // namespace vkvio::io
