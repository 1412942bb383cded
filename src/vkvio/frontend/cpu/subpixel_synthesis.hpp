// SPDX-License-Identifier: BSD-3-Clause
// Test-only (included by *_test.cpp only): renders a real image moved by a known sub-pixel rigid
// motion so that the reference and the moved image are two exposures of the same continuous
// scene. The scene is the band-limited interpolant of the real image (its Fourier series over a
// mirror-extended copy, so no wrap-around edge); motion is applied exactly to that interpolant
// (translations as phase ramps, rotations as three Fourier shears, Unser et al. 1995), and the
// sensor integrates each pixel over its 1×1 area (a sinc in frequency), optionally behind an extra
// Gaussian lens blur, both applied after the motion in the sensor frame and to the reference too.
// Point-sampling a cubic or bilinear interpolant instead smooths the moved image by an amount
// that depends on the sub-pixel fraction while the reference stays sharp: a blur difference no
// camera has, which a 7×7-pixel patch tracker reads as extra sub-pixel error.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "vkvio/core/image.hpp"

namespace vkvio::frontend::cpu::test {

/// Moves the content of each row y of `image` (CV_32F) right by shift_px(y) and filters it with the
/// real, even frequency response gain(f), f in cycles per pixel: both as one multiplication of the
/// row's spectrum. Rows are mirror-extended to twice their length first (a continuous periodic
/// signal, so the Fourier interpolant does not ring at the borders).
inline void filter_rows(cv::Mat& image, const std::function<double(double)>& gain,
                        const std::function<double(int)>& shift_px) {
  const int w = image.cols;
  const int n = 2 * w;
  std::vector<double> gains(static_cast<std::size_t>(w) + 1);
  for (int k = 0; k <= w; ++k) gains[static_cast<std::size_t>(k)] = gain(static_cast<double>(k) / n);
  cv::Mat extended(image.rows, n, CV_32F);
  for (int y = 0; y < image.rows; ++y) {
    const float* in = image.ptr<float>(y);
    float* out = extended.ptr<float>(y);
    for (int x = 0; x < w; ++x) out[x] = out[n - 1 - x] = in[x];
  }
  cv::Mat spectrum;
  cv::dft(extended, spectrum, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  for (int y = 0; y < image.rows; ++y) {
    auto* row = spectrum.ptr<std::complex<float>>(y);
    // Bin k holds frequency k/n (k ≤ w) or (k − n)/n: the ramp e^{−2πi f d} by recurrence, its
    // conjugate for the negative frequencies.
    const std::complex<double> step = std::polar(1.0, -2 * M_PI * shift_px(y) / n);
    std::complex<double> ramp = 1.0;
    for (int k = 0; k <= w; ++k) {
      const double g = gains[static_cast<std::size_t>(k)];
      if (k == w) {
        // The Nyquist bin stands for both +f and −f: keep its response real so the output stays real.
        row[k] *= static_cast<float>(g * ramp.real());
      } else {
        row[k] *= std::complex<float>(g * ramp);
        if (k > 0) row[n - k] *= std::complex<float>(g * std::conj(ramp));
      }
      ramp *= step;
    }
  }
  cv::Mat filtered;
  cv::dft(spectrum, filtered, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_ROWS | cv::DFT_REAL_OUTPUT);
  filtered(cv::Rect(0, 0, w, image.rows)).copyTo(image);
}

/// The same for columns: content of column x moves down by shift_px(x).
inline void filter_cols(cv::Mat& image, const std::function<double(double)>& gain,
                        const std::function<double(int)>& shift_px) {
  cv::Mat transposed = image.t();
  filter_rows(transposed, gain, shift_px);
  image = transposed.t();
}

inline double all_pass(double /*f*/) { return 1.0; }

inline cv::Mat to_mat(const Image16& image) {
  cv::Mat m(image.height(), image.width(), CV_32F);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) m.at<float>(y, x) = image(x, y);
  }
  return m;
}

inline Image16 round_to_image16(const cv::Mat& m) {
  Image16 image(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      image(x, y) = static_cast<uint16_t>(std::clamp(std::lround(m.at<float>(y, x)), 0L, 65535L));
    }
  }
  return image;
}

/// The sensor's response at f cycles/pixel: a Gaussian lens blur of `lens_sigma_px` (0: none beyond
/// what the real image already has) times integration over the 1×1 pixel area (sinc(f)).
inline double exposure_response(double f, double lens_sigma_px) {
  const double box = f == 0 ? 1.0 : std::sin(M_PI * f) / (M_PI * f);
  return box * std::exp(-2 * M_PI * M_PI * lens_sigma_px * lens_sigma_px * f * f);
}

/// The scene of `scene` (CV_32F) moved rigidly, then exposed: the content at p appears at
/// R(θ)(p − c) + c + t (x right, y down, θ > 0 turns x towards y). R = Sx(a)·Sy(b)·Sx(a) with
/// a = −tan(θ/2), b = sin θ, each shear a row- or column-dependent band-limited shift; the last
/// row and column passes also carry the translation and the exposure, which act in the sensor frame.
/// θ = 0, t = 0 gives the reference exposure of the same scene.
inline cv::Mat render_moved(const cv::Mat& scene, double theta, double cx, double cy, double tx, double ty,
                            double lens_sigma_px) {
  cv::Mat image = scene.clone();  // the filters write in place, and cv::Mat copies share pixels
  const double a = theta != 0 ? -std::tan(theta / 2) : 0.0;
  if (theta != 0) {
    const double b = std::sin(theta);
    filter_rows(image, all_pass, [&](int y) { return a * (y - cy); });
    filter_cols(image, all_pass, [&](int x) { return b * (x - cx); });
  }
  const auto exposure = [&](double f) { return exposure_response(f, lens_sigma_px); };
  filter_rows(image, exposure, [&](int y) { return a * (y - cy) + tx; });
  filter_cols(image, exposure, [&](int) { return ty; });
  return image;
}

/// The scene moved without any exposure (band-limited shifts only; integer shifts are exact).
inline cv::Mat move_scene(const cv::Mat& scene, double theta, double cx, double cy, double tx, double ty) {
  cv::Mat image = scene.clone();
  const double a = theta != 0 ? -std::tan(theta / 2) : 0.0;
  if (theta != 0) {
    const double b = std::sin(theta);
    filter_rows(image, all_pass, [&](int y) { return a * (y - cy); });
    filter_cols(image, all_pass, [&](int x) { return b * (x - cx); });
  }
  if (theta != 0 || tx != 0) filter_rows(image, all_pass, [&](int y) { return a * (y - cy) + tx; });
  if (ty != 0) filter_cols(image, all_pass, [&](int) { return ty; });
  return image;
}

}  // namespace vkvio::frontend::cpu::test
