// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/texture.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "vkvio/core/error.hpp"
#include "vkvio/sim/random.hpp"

namespace vkvio::sim {
namespace {

float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

/// One octave of tiling value noise: a cells × cells lattice of values in [−1, 1] from the hash of
/// (seed, octave, cell), smoothly interpolated over `period` texels.
class NoiseOctave {
 public:
  NoiseOctave(uint64_t seed, int octave, int period, int cells) : period_(period), cells_(cells) {
    lattice_.resize(static_cast<std::size_t>(cells) * cells);
    for (int y = 0; y < cells; ++y) {
      for (int x = 0; x < cells; ++x) {
        const uint64_t h = hash_combine(hash_combine(seed, static_cast<uint64_t>(octave)),
                                        static_cast<uint64_t>(y) * 65536u + static_cast<uint64_t>(x));
        lattice_[static_cast<std::size_t>(y) * cells + x] = static_cast<float>(to_unit(h)) * 2.0f - 1.0f;
      }
    }
  }
  [[nodiscard]] float at(int x, int y) const {
    const int ix = x / period_, iy = y / period_;
    const float tx = fade((static_cast<float>(x - ix * period_) + 0.5f) / static_cast<float>(period_));
    const float ty = fade((static_cast<float>(y - iy * period_) + 0.5f) / static_cast<float>(period_));
    const int ix1 = (ix + 1) % cells_, iy1 = (iy + 1) % cells_;
    const float a = value(ix, iy), b = value(ix1, iy), c = value(ix, iy1), d = value(ix1, iy1);
    const float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
    return top + (bottom - top) * ty;
  }

 private:
  [[nodiscard]] float value(int x, int y) const { return lattice_[static_cast<std::size_t>(y) * cells_ + x]; }
  int period_, cells_;
  std::vector<float> lattice_;
};

std::vector<float> make_mix(const TextureSpec& spec) {
  const int n = spec.size_texels;
  std::vector<float> img(static_cast<std::size_t>(n) * n);
  // Octaves from a quarter of the tile down to 4 texels; coarse ones dominate (shading across a
  // wall), fine ones give texture in every KLT patch.
  std::vector<NoiseOctave> octaves;
  std::vector<float> weights;
  for (int period = n / 4, k = 0; period >= 4; period /= 2, ++k) {
    octaves.emplace_back(spec.seed, k, period, n / period);
    weights.push_back(std::pow(static_cast<float>(period) / static_cast<float>(n / 4), 0.55f));
  }
  tbb::parallel_for(0, n, [&](int y) {
    for (int x = 0; x < n; ++x) {
      float v = 0.0f;
      for (std::size_t k = 0; k < octaves.size(); ++k) v += weights[k] * octaves[k].at(x, y);
      img[static_cast<std::size_t>(y) * n + x] = 60.0f * v;
    }
  });
  // Rectangles and discs of random grey, painted in order (later ones cover earlier ones): their
  // corners and edges are what FAST finds. Edges are anti-aliased over one texel (coverage from
  // the signed distance), so magnified textures show no stair steps.
  RandomStream rng(spec.seed, 0x5AA9E5);
  for (int s = 0; s < spec.shapes; ++s) {
    const double size = 6.0 * std::pow(14.0, rng.uniform());  // 6..84 texels, log-uniform
    const double aspect = 0.4 + 1.2 * rng.uniform();
    const double hw = size * aspect / 2, hh = size / aspect / 2;
    const double cx = rng.uniform() * n, cy = rng.uniform() * n;
    const float grey = static_cast<float>(rng.uniform() * 200.0 - 100.0);
    const bool disc = rng.uniform() < 0.35;
    const float keep = static_cast<float>(0.5 * rng.uniform());  // some of the noise shows through
    const int x0 = static_cast<int>(std::floor(cx - hw - 1)), x1 = static_cast<int>(std::ceil(cx + hw + 1));
    const int y0 = static_cast<int>(std::floor(cy - hh - 1)), y1 = static_cast<int>(std::ceil(cy + hh + 1));
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        // Signed distance to the outline in texels (positive inside), approximate for ellipses.
        double inside;
        if (disc) {
          const double r = std::sqrt((dx * dx) / (hw * hw) + (dy * dy) / (hh * hh));
          inside = (1.0 - r) * std::min(hw, hh);
        } else {
          inside = std::min(hw - std::abs(dx), hh - std::abs(dy));
        }
        const float alpha = static_cast<float>(std::clamp(inside + 0.5, 0.0, 1.0));
        if (alpha <= 0.0f) continue;
        float& p = img[static_cast<std::size_t>(((y % n) + n) % n) * n + static_cast<std::size_t>(((x % n) + n) % n)];
        p += alpha * ((grey + keep * p) - p);
      }
    }
  }
  // Contrast normalisation: mean 128, σ 50 (sums in double in a fixed order: deterministic).
  double sum = 0.0, sum_sq = 0.0;
  for (float v : img) {
    sum += v;
    sum_sq += static_cast<double>(v) * v;
  }
  const double mean = sum / static_cast<double>(img.size());
  const double stddev = std::sqrt(std::max(1e-9, sum_sq / static_cast<double>(img.size()) - mean * mean));
  const float scale = static_cast<float>(50.0 / stddev), offset = static_cast<float>(mean);
  for (float& v : img) v = 128.0f + (v - offset) * scale;
  return img;
}

std::vector<uint8_t> quantise(const std::vector<float>& img) {
  std::vector<uint8_t> out(img.size());
  for (std::size_t i = 0; i < img.size(); ++i) {
    out[i] = static_cast<uint8_t>(std::clamp(std::lround(img[i]), 0L, 255L));
  }
  return out;
}

}  // namespace

Texture::Texture(const TextureSpec& spec) : size_(spec.size_texels) {
  if (size_ < 8 || (size_ & (size_ - 1)) != 0) {
    throw make_error("texture size {} is not a power of two ≥ 8", size_);
  }
  std::vector<float> base(static_cast<std::size_t>(size_) * size_);
  switch (spec.kind) {
    case TextureKind::Mix: base = make_mix(spec); break;
    case TextureKind::Checker:
      if (spec.square_texels <= 0 || size_ % (2 * spec.square_texels) != 0) {
        throw make_error("checker texture: square {} texels does not tile a {} texture", spec.square_texels, size_);
      }
      for (int y = 0; y < size_; ++y) {
        for (int x = 0; x < size_; ++x) {
          const bool white = ((x / spec.square_texels) + (y / spec.square_texels)) % 2 == 0;
          base[static_cast<std::size_t>(y) * size_ + x] = white ? 220.0f : 35.0f;
        }
      }
      break;
    case TextureKind::Constant: std::fill(base.begin(), base.end(), spec.value); break;
  }
  levels_.push_back(quantise(base));
  // Mips from float averages of the float level above (keeps grey levels unbiased by rounding).
  for (int n = size_ / 2; n >= 1; n /= 2) {
    std::vector<float> next(static_cast<std::size_t>(n) * n);
    const int m = 2 * n;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const std::size_t i = static_cast<std::size_t>(2 * y) * m + static_cast<std::size_t>(2 * x);
        next[static_cast<std::size_t>(y) * n + x] = 0.25f * (base[i] + base[i + 1] + base[i + m] + base[i + m + 1]);
      }
    }
    base = std::move(next);
    levels_.push_back(quantise(base));
  }
}

float Texture::bilinear(int level, float u, float v) const {
  const int n = size_ >> level;
  const float scale = 1.0f / static_cast<float>(1 << level);
  // Texel centres at integer + 0.5.
  const float x = u * scale - 0.5f, y = v * scale - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  const int mask = n - 1;
  const int x0 = static_cast<int>(fx) & mask, y0 = static_cast<int>(fy) & mask;
  const int x1 = (x0 + 1) & mask, y1 = (y0 + 1) & mask;
  const uint8_t* t = levels_[static_cast<std::size_t>(level)].data();
  const float a = t[y0 * n + x0], b = t[y0 * n + x1], c = t[y1 * n + x0], d = t[y1 * n + x1];
  const float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
  return top + (bottom - top) * ty;
}

float Texture::sample(float u, float v, float lod) const {
  const float max_level = static_cast<float>(levels_.size() - 1);
  if (!(lod > 0.0f)) return bilinear(0, u, v);
  if (lod >= max_level) return bilinear(static_cast<int>(max_level), u, v);
  const int l0 = static_cast<int>(lod);
  const float t = lod - static_cast<float>(l0);
  const float a = bilinear(l0, u, v), b = bilinear(l0 + 1, u, v);
  return a + (b - a) * t;
}

}  // namespace vkvio::sim
