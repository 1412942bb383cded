// SPDX-License-Identifier: BSD-3-Clause
// One property suite run on every Lie group (SO3, SE3, SE2) in float and double, as Sophus runs
// its suite on every group. Float results are checked against the same computation in double, so
// a float-only precision loss (cancellation in a closed form) shows up as a failure.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "vkvio/core/se2.hpp"
#include "vkvio/core/se3.hpp"
#include "vkvio/core/so3.hpp"

namespace vkvio {
namespace {

template <typename G>
struct GroupTraits;

template <typename S>
struct GroupTraits<SO3<S>> {
  static constexpr int kDof = 3;
  static constexpr int kMatDim = 3;
  static constexpr int kPointDim = 3;
  using Scalar = S;
  template <typename T>
  using Group = SO3<T>;
};
template <typename S>
struct GroupTraits<SE3<S>> {
  static constexpr int kDof = 6;
  static constexpr int kMatDim = 4;
  static constexpr int kPointDim = 3;
  using Scalar = S;
  template <typename T>
  using Group = SE3<T>;
};
template <typename S>
struct GroupTraits<SE2<S>> {
  static constexpr int kDof = 3;
  static constexpr int kMatDim = 3;
  static constexpr int kPointDim = 2;
  using Scalar = S;
  template <typename T>
  using Group = SE2<T>;
};

/// Rotation part of a tangent: SO3 all of it, SE3 the tail, SE2 the last component.
template <typename G>
double rotation_angle(const Eigen::Matrix<double, GroupTraits<G>::kDof, 1>& xi) {
  if constexpr (GroupTraits<G>::kDof == 6) return xi.template tail<3>().norm();
  if constexpr (std::is_same_v<G, SO3<typename GroupTraits<G>::Scalar>>) return xi.norm();
  return std::abs(xi(2));
}

/// Deterministic tangents covering zero, the series branches, generic angles and near π.
template <typename G>
std::vector<Eigen::Matrix<double, GroupTraits<G>::kDof, 1>> sample_tangents() {
  constexpr int kDof = GroupTraits<G>::kDof;
  using Tangent = Eigen::Matrix<double, kDof, 1>;
  const std::vector<double> angles = {
      0.0, 1e-9, 1e-6, 3e-4, 1e-3, 0.05, 0.099, 0.101, 0.4, 1.3, 2.5, 3.0, std::numbers::pi - 1e-3};
  const Eigen::Vector3d axes[] = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.5, 0.8).normalized(),
                                  Eigen::Vector3d(-0.7, 0.1, 0.2).normalized()};
  std::vector<Tangent> out;
  int i = 0;
  for (const double angle : angles) {
    for (const auto& axis : axes) {
      Tangent xi;
      const double sign = (i % 2 == 0) ? 1.0 : -1.0;
      if constexpr (kDof == 6) {
        xi.template head<3>() = Eigen::Vector3d(0.4, -1.2, 0.7) * (0.5 + 0.1 * i);
        xi.template tail<3>() = angle * axis;
      } else if constexpr (std::is_same_v<G, SE2<typename GroupTraits<G>::Scalar>>) {
        xi << 0.8 - 0.1 * i, -0.3 + 0.05 * i, sign * angle;
      } else {
        xi = angle * axis;
      }
      out.push_back(xi);
      ++i;
    }
  }
  return out;
}

template <typename G>
class LieGroupTest : public ::testing::Test {
 protected:
  using Traits = GroupTraits<G>;
  using S = typename Traits::Scalar;
  using GroupD = typename Traits::template Group<double>;
  static constexpr int kDof = Traits::kDof;
  static constexpr int kMatDim = Traits::kMatDim;
  using TangentD = Eigen::Matrix<double, kDof, 1>;
  using Tangent = Eigen::Matrix<S, kDof, 1>;
  using MatD = Eigen::Matrix<double, kMatDim, kMatDim>;

  // Double: a few ulps of the O(1) entries (angles up to π amplify by ~10). Float: ~50 ulps.
  static double tol() { return std::is_same_v<S, float> ? 5e-6 : 1e-12; }

  static G exp(const TangentD& xi) { return G::exp(xi.template cast<S>()); }
  static MatD mat(const G& g) { return g.matrix().template cast<double>(); }
  static GroupD exp_d(const TangentD& xi) { return GroupD::exp(xi); }
};

using GroupTypes = ::testing::Types<SO3f, SO3d, SE3f, SE3d, SE2f, SE2d>;
TYPED_TEST_SUITE(LieGroupTest, GroupTypes);

TYPED_TEST(LieGroupTest, ExpMatchesMatrixExponentialOfHat) {
  using Fix = TestFixture;
  for (const auto& xi : sample_tangents<TypeParam>()) {
    const typename Fix::MatD hat_xi = Fix::GroupD::hat(xi);
    const typename Fix::MatD expected = hat_xi.exp();
    EXPECT_LT((Fix::mat(Fix::exp(xi)) - expected).norm(), 10 * Fix::tol() * (1 + xi.norm()))
        << "xi = " << xi.transpose();
  }
}

TYPED_TEST(LieGroupTest, LogInvertsExp) {
  using Fix = TestFixture;
  for (const auto& xi : sample_tangents<TypeParam>()) {
    const auto log_exp = Fix::exp(xi).log().template cast<double>().eval();
    // Near θ = π the log's sensitivity to rounding grows as 1/sin(θ/2)-ish terms do not, but the
    // rotation axis from a quaternion with w ≈ 5e-4 has ~ε/w relative error in float.
    const double scale = rotation_angle<TypeParam>(xi) > 3.0 ? 100.0 : 10.0;
    EXPECT_LT((log_exp - xi).norm(), scale * Fix::tol() * (1 + xi.norm())) << "xi = " << xi.transpose();
  }
}

TYPED_TEST(LieGroupTest, ExpInvertsLog) {
  using Fix = TestFixture;
  for (const auto& xi : sample_tangents<TypeParam>()) {
    const TypeParam g = Fix::exp(xi);
    const TypeParam g2 = TypeParam::exp(g.log());
    EXPECT_LT((Fix::mat(g2) - Fix::mat(g)).norm(), 10 * Fix::tol() * (1 + xi.norm())) << "xi = " << xi.transpose();
  }
}

TYPED_TEST(LieGroupTest, CompositionIsAssociativeAndMatchesMatrices) {
  using Fix = TestFixture;
  const auto xis = sample_tangents<TypeParam>();
  for (std::size_t i = 0; i + 2 < xis.size(); ++i) {
    const TypeParam a = Fix::exp(xis[i]);
    const TypeParam b = Fix::exp(xis[i + 1]);
    const TypeParam c = Fix::exp(xis[i + 2]);
    EXPECT_LT((Fix::mat((a * b) * c) - Fix::mat(a * (b * c))).norm(), 10 * Fix::tol() * 10);
    EXPECT_LT((Fix::mat(a * b) - Fix::mat(a) * Fix::mat(b)).norm(), 10 * Fix::tol() * 10);
  }
}

TYPED_TEST(LieGroupTest, InverseComposesToIdentity) {
  using Fix = TestFixture;
  for (const auto& xi : sample_tangents<TypeParam>()) {
    const TypeParam g = Fix::exp(xi);
    const typename Fix::MatD identity = Fix::MatD::Identity();
    EXPECT_LT((Fix::mat(g * g.inverse()) - identity).norm(), 10 * Fix::tol() * (1 + xi.norm()));
    EXPECT_LT((Fix::mat(g.inverse() * g) - identity).norm(), 10 * Fix::tol() * (1 + xi.norm()));
    EXPECT_LT((Fix::mat(g.inverse()) - Fix::mat(g).inverse()).norm(), 10 * Fix::tol() * (1 + xi.norm()));
  }
}

TYPED_TEST(LieGroupTest, AdjointConjugatesExp) {
  using Fix = TestFixture;
  const auto xis = sample_tangents<TypeParam>();
  for (std::size_t i = 0; i + 1 < xis.size(); ++i) {
    const TypeParam g = Fix::exp(xis[i]);
    const typename Fix::TangentD delta = xis[i + 1];
    const auto lhs = Fix::mat(g * Fix::exp(delta) * g.inverse());
    const typename Fix::TangentD adj_delta = g.adjoint().template cast<double>() * delta;
    const auto rhs = Fix::mat(Fix::exp(adj_delta));
    EXPECT_LT((lhs - rhs).norm(), 20 * Fix::tol() * (1 + xis[i].norm()) * (1 + delta.norm()))
        << "xi = " << xis[i].transpose() << " delta = " << delta.transpose();
  }
}

TYPED_TEST(LieGroupTest, VeeInvertsHat) {
  using Fix = TestFixture;
  for (const auto& xi : sample_tangents<TypeParam>()) {
    const typename Fix::Tangent xs = xi.template cast<typename Fix::S>();
    EXPECT_EQ(TypeParam::vee(TypeParam::hat(xs)), xs);
  }
}

TYPED_TEST(LieGroupTest, ActsOnPointsLikeItsMatrix) {
  using Fix = TestFixture;
  constexpr int kPointDim = GroupTraits<TypeParam>::kPointDim;
  using Point = Eigen::Matrix<typename Fix::S, kPointDim, 1>;
  Point p;
  if constexpr (kPointDim == 3) {
    p << 1.5, -0.25, 2.0;
  } else {
    p << 1.5, -0.25;
  }
  for (const auto& xi : sample_tangents<TypeParam>()) {
    const TypeParam g = Fix::exp(xi);
    if constexpr (kPointDim == Fix::kMatDim) {
      // SO3 acts linearly: its matrix is 3×3.
      EXPECT_LT(((g * p).template cast<double>() - Fix::mat(g) * p.template cast<double>()).norm(),
                10 * Fix::tol() * 3);
    } else {
      Eigen::Matrix<double, Fix::kMatDim, 1> ph;
      ph << p.template cast<double>(), 1.0;
      const Eigen::Matrix<double, Fix::kMatDim, 1> expected = Fix::mat(g) * ph;
      EXPECT_LT(((g * p).template cast<double>() - expected.template head<kPointDim>()).norm(), 10 * Fix::tol() * 3);
    }
  }
}

// SO3 only: the Jacobians of the exponential map against central differences taken in double
// (h = 1e-6: truncation ~h² ≈ 1e-12, rounding ~ε/h ≈ 1e-10).
template <typename S>
class So3JacobianTest : public ::testing::Test {};
using ScalarTypes = ::testing::Types<float, double>;
TYPED_TEST_SUITE(So3JacobianTest, ScalarTypes);

double jac_tol() { return 1e-8; }
template <typename S>
double scalar_tol() {
  return std::is_same_v<S, float> ? 2e-6 : jac_tol();
}

TYPED_TEST(So3JacobianTest, RightJacobianMatchesNumeric) {
  const double h = 1e-6;
  for (const Eigen::Vector3d& omega : sample_tangents<SO3<TypeParam>>()) {
    Eigen::Matrix3d numeric;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      const Eigen::Vector3d plus = (SO3d::exp(omega).inverse() * SO3d::exp(omega + e)).log();
      const Eigen::Vector3d minus = (SO3d::exp(omega).inverse() * SO3d::exp(omega - e)).log();
      numeric.col(i) = (plus - minus) / (2 * h);
    }
    const Eigen::Matrix3d analytic = SO3<TypeParam>::right_jacobian(omega.cast<TypeParam>()).template cast<double>();
    EXPECT_LT((analytic - numeric).norm(), scalar_tol<TypeParam>()) << "omega = " << omega.transpose();
  }
}

TYPED_TEST(So3JacobianTest, LeftJacobianMatchesNumeric) {
  const double h = 1e-6;
  for (const Eigen::Vector3d& omega : sample_tangents<SO3<TypeParam>>()) {
    Eigen::Matrix3d numeric;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      const Eigen::Vector3d plus = (SO3d::exp(omega + e) * SO3d::exp(omega).inverse()).log();
      const Eigen::Vector3d minus = (SO3d::exp(omega - e) * SO3d::exp(omega).inverse()).log();
      numeric.col(i) = (plus - minus) / (2 * h);
    }
    const Eigen::Matrix3d analytic = SO3<TypeParam>::left_jacobian(omega.cast<TypeParam>()).template cast<double>();
    EXPECT_LT((analytic - numeric).norm(), scalar_tol<TypeParam>()) << "omega = " << omega.transpose();
  }
}

TYPED_TEST(So3JacobianTest, RightJacobianInverseIsDerivativeOfLog) {
  // d/dδ log(Exp(ω) Exp(δ)) at δ = 0 is J_r⁻¹(ω). Skip near π where log's derivative blows up
  // numerically (the closed form is still fine there, checked by the product below).
  const double h = 1e-6;
  for (const Eigen::Vector3d& omega : sample_tangents<SO3<TypeParam>>()) {
    const Eigen::Matrix3d inv = SO3<TypeParam>::right_jacobian_inverse(omega.cast<TypeParam>()).template cast<double>();
    const Eigen::Matrix3d jr = SO3d::right_jacobian(omega);
    // Product with the double J_r: tolerance grows with ‖J_r⁻¹‖ ≈ θ/2 cot… ≤ ~1e3 near π.
    EXPECT_LT((inv * jr - Eigen::Matrix3d::Identity()).norm(), scalar_tol<TypeParam>() * (1 + inv.norm()))
        << "omega = " << omega.transpose();
    if (omega.norm() > 3.0) continue;
    Eigen::Matrix3d numeric;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      numeric.col(i) = ((SO3d::exp(omega) * SO3d::exp(e)).log() - (SO3d::exp(omega) * SO3d::exp(-e)).log()) / (2 * h);
    }
    EXPECT_LT((inv - numeric).norm(), scalar_tol<TypeParam>() * (1 + inv.norm())) << "omega = " << omega.transpose();
  }
}

TYPED_TEST(So3JacobianTest, LeftJacobianInverseInvertsLeftJacobian) {
  for (const Eigen::Vector3d& omega : sample_tangents<SO3<TypeParam>>()) {
    const Eigen::Matrix3d inv = SO3<TypeParam>::left_jacobian_inverse(omega.cast<TypeParam>()).template cast<double>();
    const Eigen::Matrix3d jl = SO3d::left_jacobian(omega);
    EXPECT_LT((inv * jl - Eigen::Matrix3d::Identity()).norm(), scalar_tol<TypeParam>() * (1 + inv.norm()))
        << "omega = " << omega.transpose();
  }
}

TYPED_TEST(So3JacobianTest, RightJacobianIsLeftJacobianTransposed) {
  // J_r(ω) = J_l(−ω) = J_l(ω)ᵀ: an identity of the closed forms, not of the implementation.
  for (const Eigen::Vector3d& omega : sample_tangents<SO3<TypeParam>>()) {
    const auto w = omega.cast<TypeParam>().eval();
    EXPECT_LT((SO3<TypeParam>::right_jacobian(w) - SO3<TypeParam>::left_jacobian(w).transpose()).norm(),
              (std::is_same_v<TypeParam, float> ? 1e-6 : 1e-14));
  }
}

// Known values.
TEST(So3, ExpOfQuarterTurnAboutZMapsXToY) {
  const SO3d R = SO3d::exp(Eigen::Vector3d(0, 0, std::numbers::pi / 2));
  EXPECT_LT((R * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_NEAR(R.unit_quaternion().w(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(R.unit_quaternion().z(), std::sqrt(0.5), 1e-15);
  const SO3f Rf = SO3f::exp(Eigen::Vector3f(0, 0, std::numbers::pi_v<float> / 2));
  EXPECT_LT((Rf * Eigen::Vector3f(1, 0, 0) - Eigen::Vector3f(0, 1, 0)).norm(), 1e-6f);
}

TEST(So3, LogOfHalfTurnHasAnglePi) {
  const SO3d R(Eigen::Quaterniond(0, 0, 1, 0));  // π about y
  EXPECT_LT((R.log() - Eigen::Vector3d(0, std::numbers::pi, 0)).norm(), 1e-15);
  // The same rotation with the quaternion sign flipped has the same log.
  const SO3d R2(Eigen::Quaterniond(-1e-9, 0, -1, 0));
  EXPECT_NEAR(R2.log().norm(), std::numbers::pi, 1e-8);
}

TEST(So3, MatrixConstructorRoundTrips) {
  const SO3d R = SO3d::exp(Eigen::Vector3d(0.3, -0.2, 1.1));
  const SO3d R2(R.matrix());
  EXPECT_LT((R2.matrix() - R.matrix()).norm(), 1e-14);
}

TEST(Se3, ExpOfPureTranslationIsThatTranslation) {
  Eigen::Matrix<double, 6, 1> xi;
  xi << 1, 2, 3, 0, 0, 0;
  const SE3d T = SE3d::exp(xi);
  EXPECT_EQ(T.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_LT((T.rotation_matrix() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(Se3, ExpOfScrewAboutZ) {
  // Rotation π/2 about z with υ = (1, 0, 0): t = J_l υ = (sinθ/θ, (1−cosθ)/θ, 0) = (2/π, 2/π, 0).
  Eigen::Matrix<double, 6, 1> xi;
  xi << 1, 0, 0, 0, 0, std::numbers::pi / 2;
  const SE3d T = SE3d::exp(xi);
  EXPECT_LT((T.translation() - Eigen::Vector3d(2 / std::numbers::pi, 2 / std::numbers::pi, 0)).norm(), 1e-15);
  EXPECT_LT((T * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(2 / std::numbers::pi, 1 + 2 / std::numbers::pi, 0)).norm(),
            1e-15);
}

TEST(Se3, InverseMapsBack) {
  const SE3d T(SO3d::exp(Eigen::Vector3d(0.1, 0.2, -0.3)), Eigen::Vector3d(4, -5, 6));
  const Eigen::Vector3d p(0.5, 1.5, -2.5);
  EXPECT_LT((T.inverse() * (T * p) - p).norm(), 1e-14);
}

TEST(Se2, ExpOfQuarterTurn) {
  // θ = π/2, υ = (1, 0): t = V υ = (sinθ/θ, (1−cosθ)/θ) = (2/π, 2/π).
  const SE2d T = SE2d::exp(Eigen::Vector3d(1, 0, std::numbers::pi / 2));
  EXPECT_NEAR(T.angle(), std::numbers::pi / 2, 1e-15);
  EXPECT_LT((T.translation() - Eigen::Vector2d(2 / std::numbers::pi, 2 / std::numbers::pi)).norm(), 1e-15);
  EXPECT_LT((T * Eigen::Vector2d(1, 0) - Eigen::Vector2d(2 / std::numbers::pi, 1 + 2 / std::numbers::pi)).norm(),
            1e-15);
}

TEST(Se2, ConstructorFromAngleMatchesExp) {
  const SE2d a(0.7, Eigen::Vector2d(1, 2));
  EXPECT_NEAR(a.angle(), 0.7, 1e-15);
  EXPECT_EQ(a.translation(), Eigen::Vector2d(1, 2));
  const SE2d b = SE2d::exp(a.log());
  EXPECT_LT((b.matrix() - a.matrix()).norm(), 1e-14);
}

TEST(Se2, FloatVMatrixKeepsPrecisionAtSmallAngles) {
  // (1 − cos θ)/θ computed naively in float loses all digits near θ = 1e-3; compare to double.
  for (const double theta : {4e-4, 1e-3, 3e-3, 1e-2}) {
    const Eigen::Matrix2d vf = SE2f::v_matrix(static_cast<float>(theta)).cast<double>();
    const Eigen::Matrix2d vd = SE2d::v_matrix(theta);
    EXPECT_LT((vf - vd).norm(), 1e-6) << "theta = " << theta;
  }
}

}  // namespace
}  // namespace vkvio
