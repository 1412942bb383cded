// SPDX-License-Identifier: BSD-3-Clause
// A ROS 2 bag folder's metadata.yaml (rosbag2's storage identifier, compression, file list) beside
// a database that is not there or is the rest of the input: opened and scanned as the reader does.
// The first byte picks whether the input is the YAML (with no database) or the database bytes
// (with a fixed metadata.yaml naming it).
#include <string_view>

#include "../fuzz_target.hpp"
#include "vkvio/io/ros2_bag_db.hpp"

VKVIO_FUZZ_TARGET(ros2_bag_metadata) {
  namespace fz = vkvio::fuzz;
  namespace io = vkvio::io;
  const auto [choice, rest] = fz::select(data, 2);
  const auto folder = fz::scratch_dir(choice == 0 ? "ros2_bag_yaml" : "ros2_bag_db");
  std::filesystem::remove(folder / "fuzz_0.db3");
  if (choice == 0) {
    fz::write_bytes(folder / "metadata.yaml", rest);
  } else {
    fz::write_text(folder / "metadata.yaml",
                   "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                   "  relative_file_paths:\n    - fuzz_0.db3\n  compression_format: \"\"\n  compression_mode: \"\"\n");
    fz::write_bytes(folder / "fuzz_0.db3", rest);
  }
  fz::expect_clean_errors([&] {
    io::Ros2BagDb bag(folder);
    std::vector<io::BagMessageRef> refs;
    (void)bag.scan([](std::size_t) { return true; }, [&](const io::BagMessage& m) { refs.push_back(m.ref); },
                   [](uint64_t, uint64_t) {});
    for (const io::BagMessageRef& ref : refs) (void)bag.read(ref);
  });
}
