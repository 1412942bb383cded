// SPDX-License-Identifier: BSD-3-Clause
// A ROS 1 bag file (format 2.0: records of header fields and data, chunks plain, bz2 or lz4):
// opened, every message scanned and read again by its reference, as the bag dataset reader does.
#include "../fuzz_target.hpp"
#include "vkvio/io/ros1_bag_file.hpp"

VKVIO_FUZZ_TARGET(ros1_bag) {
  namespace fz = vkvio::fuzz;
  namespace io = vkvio::io;
  const auto path = fz::scratch_dir("ros1_bag") / "fuzz.bag";
  fz::write_bytes(path, data);
  fz::expect_clean_errors([&] {
    io::Ros1BagFile bag(path);
    std::vector<io::BagMessageRef> refs;
    (void)bag.scan([](std::size_t) { return true; },
                   [&](const io::BagMessage& m) {
                     if (m.topic >= bag.topics().size()) throw fz::ContractViolation("a message of an unknown topic");
                     refs.push_back(m.ref);
                   },
                   [](uint64_t, uint64_t) {});
    for (const io::BagMessageRef& ref : refs) (void)bag.read(ref);
  });
}
