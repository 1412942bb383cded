// SPDX-License-Identifier: BSD-3-Clause
// MCAP (io/mcap_file.cpp): the linear scan over records and chunks (plain, zstd, lz4), reading
// every message found again by its reference (it must give the same bytes), and opening the file
// as a bag dataset as `vkvio info` does.
#include <string>

#include "../fuzz_target.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/bag_dataset_reader.hpp"
#include "vkvio/io/mcap_file.hpp"

VKVIO_FUZZ_TARGET(mcap) {
  namespace fz = vkvio::fuzz;
  const auto path = fz::scratch_dir("mcap") / "input.mcap";
  fz::write_bytes(path, data);
  fz::expect_clean_errors([&] {
    vkvio::io::McapFile file(path);
    std::vector<std::pair<vkvio::io::BagMessageRef, std::vector<uint8_t>>> seen;
    (void)file.scan([](std::size_t) { return true; },
                    [&](const vkvio::io::BagMessage& m) {
                      seen.emplace_back(m.ref, std::vector<uint8_t>(m.bytes.begin(), m.bytes.end()));
                    },
                    [](uint64_t, uint64_t) {});
    for (const auto& [ref, bytes] : seen) {
      if (file.read(ref) != bytes) throw fz::ContractViolation("read() gave other bytes than scan() for a message");
    }
  });
  vkvio::io::BagOptions options;
  options.on_warning = [](const std::string&) {};
  options.on_progress = [](uint64_t, uint64_t) {};
  fz::expect_clean_errors([&] {
    const auto reader = vkvio::io::open_bag(path, options);
    if (reader->info().num_frames > 0) (void)reader->load_frame(0);
  });
}
