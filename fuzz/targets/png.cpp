// SPDX-License-Identifier: BSD-3-Clause
// PNG decoding through libpng: the header-only size read and both decoders (16- and 8-bit).
#include "../fuzz_target.hpp"
#include "vkvio/io/png_io.hpp"

VKVIO_FUZZ_TARGET(png) {
  namespace fz = vkvio::fuzz;
  const auto path = fz::scratch_dir("png") / "image.png";
  fz::write_bytes(path, data);
  fz::expect_clean_errors([&] { (void)vkvio::io::read_png_size(path); });
  fz::expect_clean_errors([&] { (void)vkvio::io::read_png_as_u16(path); });
  fz::expect_clean_errors([&] { (void)vkvio::io::read_png_u8(path); });
}
