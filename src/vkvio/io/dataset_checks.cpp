// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_checks.hpp"

#include "vkvio/core/error.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::io {

void check_against_calibration(const DatasetReader& reader, const camera::Calibration& calibration,
                               std::string_view calibration_name) {
  const DatasetInfo& info = reader.info();
  if (info.num_cameras != calibration.num_cameras()) {
    throw make_error("dataset {} has {} camera{}, calibration {} has {}", info.root.string(), info.num_cameras,
                     info.num_cameras == 1 ? "" : "s", calibration_name, calibration.num_cameras());
  }
  for (std::size_t cam = 0; cam < info.num_cameras && cam < calibration.resolution.size(); ++cam) {
    const Eigen::Vector2i& expected = calibration.resolution[cam];
    if (expected.x() == 0 && expected.y() == 0) continue;
    const Eigen::Vector2i& found = info.resolution[cam];
    if (found != expected) {
      const std::filesystem::path image = reader.image_path(0, cam);
      throw make_error("{}: image of camera {} ({}) is {}x{} but calibration {} has resolution {}x{} for it",
                       image.empty() ? info.root.string() : image.string(), cam, info.camera_names.at(cam), found.x(),
                       found.y(), calibration_name, expected.x(), expected.y());
    }
  }
}

void check_all_image_sizes(const DatasetReader& reader) {
  const DatasetInfo& info = reader.info();
  for (std::size_t index = 0; index < info.num_frames; ++index) {
    for (std::size_t cam = 0; cam < info.num_cameras; ++cam) {
      const std::filesystem::path path = reader.image_path(index, cam);
      if (path.empty()) return;  // a reader that cannot name its files cannot be checked this way
      const PngSize size = read_png_size(path);
      check_frame_image_size({size.width, size.height}, path, info.resolution[cam], info.camera_names.at(cam));
    }
  }
}

}  // namespace vkvio::io
