// SPDX-License-Identifier: BSD-3-Clause
#include "frontend_bench_frames.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "vkvio/core/error.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::bench {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> sorted_pngs(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".png") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// A large mosaic of the real texture photos (each tile nearest-resized to 512 px high).
Image16 texture_mosaic(const fs::path& shared_dir, int min_width, int min_height) {
  std::vector<Image16> photos;
  for (const fs::path& p : sorted_pngs(shared_dir / "data" / "textures")) photos.push_back(io::read_png_as_u16(p));
  for (const fs::path& p : sorted_pngs(shared_dir / "data" / "euroc_v101_first95" / "mav0" / "cam0" / "data")) {
    if (photos.size() >= 12) break;
    photos.push_back(io::read_png_as_u16(p));
  }
  if (photos.empty())
    throw Error(
        fmt::format("{}: no texture PNGs found (pass --shared-dir)", (shared_dir / "data" / "textures").string()));
  Image16 mosaic(min_width, min_height);
  const int tile_h = 512;
  int x0 = 0, y0 = 0, index = 0;
  while (y0 < min_height) {
    const Image16& photo = photos[static_cast<std::size_t>(index++) % photos.size()];
    const int tile_w = std::max(64, photo.width() * tile_h / std::max(1, photo.height()));
    for (int y = y0; y < std::min(min_height, y0 + tile_h); ++y) {
      for (int x = x0; x < std::min(min_width, x0 + tile_w); ++x) {
        const int sx = std::min(photo.width() - 1, (x - x0) * photo.height() / tile_h);
        const int sy = std::min(photo.height() - 1, (y - y0) * photo.height() / tile_h);
        mosaic(x, y) = photo(sx, sy);
      }
    }
    x0 += tile_w;
    if (x0 >= min_width) {
      x0 = 0;
      y0 += tile_h;
    }
  }
  return mosaic;
}

}  // namespace

std::vector<FrameSet> make_frames(const Case& c, const fs::path& shared_dir, int count) {
  std::vector<FrameSet> frames;
  if (c.real_euroc) {
    const auto left = sorted_pngs(shared_dir / "data" / "euroc_v101_first95" / "mav0" / "cam0" / "data");
    const auto right = sorted_pngs(shared_dir / "data" / "euroc_v101_first95" / "mav0" / "cam1" / "data");
    const std::size_t n = std::min(left.size(), right.size());
    if (n == 0) throw Error(fmt::format("{}: EuRoC frames not found (pass --shared-dir)", shared_dir.string()));
    std::vector<Image16> l, r;
    for (std::size_t i = 0; i < n; ++i) {
      l.push_back(io::read_png_as_u16(left[i]));
      r.push_back(io::read_png_as_u16(right[i]));
    }
    for (int f = 0; f < count; ++f) {
      // Forth and back through the 95 real frames, so consecutive frames stay consecutive.
      const std::size_t period = 2 * n - 2;
      std::size_t i = static_cast<std::size_t>(f) % period;
      if (i >= n) i = period - i;
      FrameSet set;
      set.t_ns = int64_t{f} * 50'000'000;
      set.frame_index = static_cast<std::size_t>(f);
      set.images = {l[i], r[i]};
      frames.push_back(std::move(set));
    }
    return frames;
  }
  const int margin = 160;
  const Image16 mosaic = texture_mosaic(shared_dir, c.width + 2 * margin + 8 * c.cameras, c.height + 2 * margin);
  for (int f = 0; f < count; ++f) {
    // A smooth back-and-forth motion of up to ±60 px (≈1.5 px per frame).
    const double phase = 2.0 * M_PI * f / 160.0;
    const int dx = static_cast<int>(std::lround(60 * std::sin(phase)));
    const int dy = static_cast<int>(std::lround(30 * std::sin(0.5 * phase)));
    FrameSet set;
    set.t_ns = int64_t{f} * 50'000'000;
    set.frame_index = static_cast<std::size_t>(f);
    for (int cam = 0; cam < c.cameras; ++cam) {
      Image16 image(c.width, c.height);
      for (int y = 0; y < c.height; ++y) {
        const uint16_t* src = &mosaic(margin + dx + 8 * cam, margin + dy + y);
        std::copy(src, src + c.width, &image(0, y));
      }
      set.images.push_back(std::move(image));
    }
    frames.push_back(std::move(set));
  }
  return frames;
}

bool all_eight_bit(const std::vector<FrameSet>& frames) {
  return std::all_of(frames.begin(), frames.end(), [](const FrameSet& set) {
    return std::all_of(set.images.begin(), set.images.end(), [](const Image16& image) {
      return std::all_of(image.data(), image.data() + image.size(), [](uint16_t v) { return (v & 0xFFu) == 0; });
    });
  });
}

}  // namespace vkvio::bench
