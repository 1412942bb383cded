// SPDX-License-Identifier: BSD-3-Clause
// Kannala-Brandt 4: d(θ) = θ(1 + k1θ² + k2θ⁴ + k3θ⁶ + k4θ⁸) with θ = atan2(r, z).
// Off the axis it is valid everywhere (points behind the camera included); on the axis it is the
// pinhole. Unprojection inverts d(θ) by Newton from θ = θ_d: Basalt's 3 iterations, then more only
// where those 3 have not converged, and a bracketed solve on [0, θ_max] where Newton from θ_d fails
// near the polynomial's fold θ_max (see unproject_kb4).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "vkvio/camera/camera_model_detail.hpp"

namespace vkvio::camera::detail {
namespace {

template <typename Scalar>
struct Kb4Poly {
  Scalar k1, k2, k3, k4;
  /// d(θ)
  Scalar value(Scalar theta) const {
    const Scalar t2 = theta * theta;
    return theta * (Scalar(1) + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4))));
  }
  /// d'(θ)
  Scalar derivative(Scalar theta) const {
    const Scalar t2 = theta * theta;
    return Scalar(1) + t2 * (Scalar(3) * k1 + t2 * (Scalar(5) * k2 + t2 * (Scalar(7) * k3 + t2 * Scalar(9) * k4)));
  }
};

/// θ_max: the first zero of d'(θ) in (0, π] (where the lens image stops growing outwards), or π
/// when d' stays positive. d' is a polynomial in θ², so a coarse scan finds its first sign change
/// and bisection narrows it to the Scalar's precision.
template <typename Scalar>
Scalar fold_angle(const Kb4Poly<Scalar>& poly) {
  constexpr int kScanSteps = 128;
  const Scalar pi = Scalar(M_PI);
  Scalar lo = Scalar(0);
  for (int i = 1; i <= kScanSteps; ++i) {
    Scalar hi = pi * Scalar(i) / Scalar(kScanSteps);
    if (poly.derivative(hi) <= Scalar(0)) {
      for (int j = 0; j < 60 && hi - lo > std::numeric_limits<Scalar>::epsilon() * hi; ++j) {
        const Scalar mid = Scalar(0.5) * (lo + hi);
        (poly.derivative(mid) > Scalar(0) ? lo : hi) = mid;
      }
      return lo;
    }
    lo = hi;
  }
  return pi;
}

/// The θ in [0, θ_max] with d(θ) = θ_d, where d increases monotonically: Newton steps that stay
/// inside the bracket [lo, hi] around the root, bisection otherwise. Nothing when θ_d ≥ d(θ_max)
/// (the pixel lies beyond the lens image).
template <typename Scalar>
std::optional<Scalar> solve_theta_bracketed(const Kb4Poly<Scalar>& poly, Scalar theta_d, Scalar tolerance) {
  Scalar lo = Scalar(0);
  Scalar hi = fold_angle(poly);
  if (poly.value(hi) - theta_d < Scalar(0)) return std::nullopt;
  Scalar theta = std::min(theta_d, Scalar(0.5) * (lo + hi));
  for (int i = 0; i < 200; ++i) {
    const Scalar residual = poly.value(theta) - theta_d;
    if (std::abs(residual) < tolerance) return theta;
    (residual < Scalar(0) ? lo : hi) = theta;
    const Scalar slope = poly.derivative(theta);
    Scalar next = Scalar(0.5) * (lo + hi);  // bisection, unless the Newton step stays inside the bracket
    if (slope > Scalar(0)) {
      const Scalar newton = theta - residual / slope;
      if (newton > lo && newton < hi) next = newton;
    }
    if (next == theta) return theta;  // the bracket cannot shrink further at this precision
    theta = next;
  }
  return theta;
}

}  // namespace

template <typename Scalar>
bool project_kb4(const typename ModelTypes<Scalar>::VecX& params, Scalar rpmax,
                 const typename ModelTypes<Scalar>::Vec3& p, typename ModelTypes<Scalar>::Vec2& px_out,
                 typename ModelTypes<Scalar>::Mat23* d_px_d_p, typename ModelTypes<Scalar>::Mat2X* d_px_d_params) {
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Kb4Poly<Scalar> poly{params[4], params[5], params[6], params[7]};
  const Scalar x = p.x(), y = p.y(), z = p.z();
  const Scalar r2 = x * x + y * y;
  const Scalar r = std::sqrt(r2);
  if (r <= eps_sqrt<Scalar>()) {
    // On the optical axis the distortion is the identity to first order: the pinhole.
    const bool valid = project_pinhole<Scalar>(params.template head<4>(), rpmax, p, px_out, d_px_d_p, nullptr);
    if (d_px_d_params != nullptr) {
      auto& J = *d_px_d_params;
      J(0, 0) = x / z;
      J(1, 1) = y / z;
      J(0, 2) = Scalar(1);
      J(1, 3) = Scalar(1);
    }
    return valid;
  }
  const Scalar theta = std::atan2(r, z);
  const Scalar d = poly.value(theta);
  const Scalar s = d / r;  // u = fx·s·x + cx
  px_out << fx * s * x + cx, fy * s * y + cy;
  if (d_px_d_p != nullptr) {
    const Scalar rho2 = r2 + z * z;
    const Scalar d_theta_d_r = z / rho2;
    const Scalar d_theta_d_z = -r / rho2;
    const Scalar dd = poly.derivative(theta);
    // s(r, z): ds/dr = (d'·dθ/dr·r − d)/r², ds/dz = d'·dθ/dz / r; dr/dx = x/r.
    const Scalar d_s_d_r = (dd * d_theta_d_r * r - d) / r2;
    const Scalar d_s_d_x = d_s_d_r * x / r;
    const Scalar d_s_d_y = d_s_d_r * y / r;
    const Scalar d_s_d_z = dd * d_theta_d_z / r;
    *d_px_d_p << fx * (s + x * d_s_d_x), fx * x * d_s_d_y, fx * x * d_s_d_z,  //
        fy * y * d_s_d_x, fy * (s + y * d_s_d_y), fy * y * d_s_d_z;
  }
  if (d_px_d_params != nullptr) {
    auto& J = *d_px_d_params;
    J(0, 0) = s * x;
    J(1, 1) = s * y;
    J(0, 2) = Scalar(1);
    J(1, 3) = Scalar(1);
    Scalar theta_pow = theta * theta * theta;  // d/dk_i d(θ) = θ^(2i+1)
    for (int i = 0; i < 4; ++i) {
      J(0, 4 + i) = fx * x / r * theta_pow;
      J(1, 4 + i) = fy * y / r * theta_pow;
      theta_pow *= theta * theta;
    }
  }
  return true;
}

template <typename Scalar>
bool unproject_kb4(const typename ModelTypes<Scalar>::VecX& params, Scalar /*rpmax*/,
                   const typename ModelTypes<Scalar>::Vec2& px, typename ModelTypes<Scalar>::Vec3& b_out,
                   typename ModelTypes<Scalar>::Mat32* d_b_d_px) {
  const Scalar fx = params[0], fy = params[1], cx = params[2], cy = params[3];
  const Kb4Poly<Scalar> poly{params[4], params[5], params[6], params[7]};
  const Scalar mx = (px.x() - cx) / fx;
  const Scalar my = (px.y() - cy) / fy;
  const Scalar theta_d = std::sqrt(mx * mx + my * my);
  if (theta_d <= eps_sqrt<Scalar>()) {
    // As Basalt: on the axis the bearing is (m, 1), not normalised (‖·‖ − 1 < 1e-5).
    b_out << mx, my, Scalar(1);
    if (d_b_d_px != nullptr) {
      *d_b_d_px << Scalar(1) / fx, Scalar(0), Scalar(0), Scalar(1) / fy, Scalar(0), Scalar(0);
    }
    return true;
  }
  // Basalt stops after 3 iterations. Where they converge (msdmi: θ < 62°, Odyssey+: θ < 57°) the
  // result is Basalt's to 1e-9 px; beyond, Basalt's bearing reprojects up to 7 px away (msdmi
  // corners), so we keep iterating there (at most 20 in all).
  const Scalar tolerance = Scalar(16) * std::numeric_limits<Scalar>::epsilon() * std::max(Scalar(1), theta_d);
  const auto solved = [&](Scalar t) {
    return std::isfinite(t) && std::abs(poly.value(t) - theta_d) < Scalar(1e3) * tolerance &&
           poly.derivative(t) > Scalar(0) && t >= Scalar(0) && t <= Scalar(M_PI);
  };
  Scalar theta = theta_d;
  for (int i = 0; i < 20; ++i) {
    const Scalar residual = poly.value(theta) - theta_d;
    if (i >= 3 && std::abs(residual) < tolerance) break;
    theta -= residual / poly.derivative(theta);
  }
  bool valid = solved(theta);
  if (!valid) {
    // Newton from θ_d fails close to the fold θ_max, where d'(θ) → 0: there θ_d lies near or past
    // θ_max (Odyssey+: θ_d ≥ 1.25 rad against θ_max = 1.259 rad, the ring 335-379 px from the
    // principal point), and the steps leave for the folded branch or diverge. The bracketed solve
    // finds the ray wherever one exists; pixels with θ_d ≥ d(θ_max) have none (no unique ray) and
    // stay invalid.
    if (const auto bracketed = solve_theta_bracketed(poly, theta_d, tolerance)) {
      theta = *bracketed;
      valid = solved(theta);
    }
  }
  const Scalar sin_t = std::sin(theta);
  const Scalar cos_t = std::cos(theta);
  const Scalar g = sin_t / theta_d;
  b_out << g * mx, g * my, cos_t;
  if (d_b_d_px != nullptr) {
    // Implicit derivative of the solved θ: dθ/dθ_d = 1/d'(θ).
    const Scalar d_theta = Scalar(1) / poly.derivative(theta);
    const Scalar d_g = (cos_t * d_theta * theta_d - sin_t) / (theta_d * theta_d);
    const Scalar ux = mx / theta_d, uy = my / theta_d;          // dθ_d/dm
    *d_b_d_px << (g + mx * d_g * ux) / fx, mx * d_g * uy / fy,  //
        my * d_g * ux / fx, (g + my * d_g * uy) / fy,           //
        -sin_t * d_theta * ux / fx, -sin_t * d_theta * uy / fy;
  }
  return valid;
}

VKVIO_INSTANTIATE_CAMERA_MODEL(kb4, float)
VKVIO_INSTANTIATE_CAMERA_MODEL(kb4, double)

}  // namespace vkvio::camera::detail
