// SPDX-License-Identifier: BSD-3-Clause
// KITTI frame times: a raw drive's image_00/timestamps.txt (local clock time, one per line) or an
// odometry sequence's times.txt (seconds). The first byte picks the layout; two 16x12 frames of
// images sit beside it.
#include <fmt/format.h>

#include "../fixtures.hpp"
#include "../fuzz_target.hpp"
#include "vkvio/io/dataset_summary.hpp"
#include "vkvio/io/kitti_dataset_reader.hpp"
#include "vkvio/io/png_io.hpp"

namespace {

void write_images(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "0000000001.png")) return;
  vkvio::Image8 image(16, 12);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 16; ++x) image(x, y) = static_cast<uint8_t>(x * 11 + y * 5);
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 2; ++i) vkvio::io::write_png(dir / fmt::format("{:010d}.png", i), image);
}

}  // namespace

VKVIO_FUZZ_TARGET(kitti_timestamps) {
  namespace fz = vkvio::fuzz;
  namespace io = vkvio::io;
  const auto [choice, rest] = fz::select(data, 2);
  const bool raw = choice == 0;
  const auto root = fz::scratch_dir(raw ? "kitti_timestamps_raw" : "kitti_timestamps_odometry");
  const char* const raw_cameras[] = {"image_00/data", "image_01/data"};
  const char* const odometry_cameras[] = {"image_0", "image_1"};
  for (const char* camera : raw ? raw_cameras : odometry_cameras) write_images(root / camera);
  fz::write_bytes(raw ? root / "image_00" / "timestamps.txt" : root / "times.txt", rest);
  fz::expect_clean_errors([&] {
    const io::KittiDatasetReader reader(root, raw ? io::DatasetFormat::KittiRaw : io::DatasetFormat::KittiOdometry);
    (void)io::format_dataset_summary(io::summarize_dataset(reader));
  });
}
