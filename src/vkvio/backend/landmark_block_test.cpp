// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/landmark_block.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>

namespace vkvio::backend {
namespace {

// A random landmark seen in 5 frames whose poses sit at arbitrary offsets of a 40-D system.
struct RandomProblem {
  std::vector<int> offsets{0, 6, 18, 24, 34};
  int n = 40;
  int num_obs = 6;
  Eigen::MatrixXd Jp;  // 2·num_obs × n (global columns)
  Eigen::MatrixXd Jl;  // 2·num_obs × 3
  Eigen::VectorXd r;
  LandmarkBlock<double> block;

  explicit RandomProblem(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0, 1);
    const int rows = 2 * num_obs;
    Jp = Eigen::MatrixXd::Zero(rows, n);
    Jl = Eigen::MatrixXd::Zero(rows, 3);
    r = Eigen::VectorXd::Zero(rows);
    block.reset(offsets, rows);
    for (int o = 0; o < num_obs; ++o) {
      const int host_slot = o == 0 ? -1 : 0;  // the first observation is the host's own
      const int target_slot = o == 0 ? -1 : 1 + (o - 1) % 4;
      Eigen::Matrix<double, 2, 6> Jh;
      Eigen::Matrix<double, 2, 6> Jt;
      Eigen::Matrix<double, 2, 3> Jlm;
      Eigen::Vector2d ro;
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 6; ++j) {
          Jh(i, j) = g(rng);
          Jt(i, j) = g(rng);
        }
        for (int j = 0; j < 3; ++j) Jlm(i, j) = g(rng);
        ro(i) = g(rng);
      }
      block.set_observation_rows(2 * o, host_slot, Jh, target_slot, Jt, Jlm, ro);
      if (host_slot >= 0) Jp.block<2, 6>(2 * o, offsets[host_slot]) += Jh;
      if (target_slot >= 0) Jp.block<2, 6>(2 * o, offsets[target_slot]) += Jt;
      Jl.middleRows<2>(2 * o) = Jlm;
      r.segment<2>(2 * o) = ro;
    }
  }
};

TEST(LandmarkBlock, QrEliminationEqualsSchurComplement) {
  RandomProblem p(7);
  p.block.eliminate_landmark();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p.n, p.n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(p.n);
  p.block.add_to_reduced_system(H, b);

  // Normal equations of [Jp | Jl], landmark eliminated by the Schur complement.
  const Eigen::MatrixXd Hpp = p.Jp.transpose() * p.Jp;
  const Eigen::MatrixXd Hpl = p.Jp.transpose() * p.Jl;
  const Eigen::Matrix3d Hll_inv = (p.Jl.transpose() * p.Jl).inverse();
  const Eigen::MatrixXd H_schur = Hpp - Hpl * Hll_inv * Hpl.transpose();
  const Eigen::VectorXd b_schur = p.Jp.transpose() * p.r - Hpl * Hll_inv * (p.Jl.transpose() * p.r);
  EXPECT_LT((H - H_schur).cwiseAbs().maxCoeff(), 1e-10 * H_schur.cwiseAbs().maxCoeff());
  EXPECT_LT((b - b_schur).cwiseAbs().maxCoeff(), 1e-10 * b_schur.cwiseAbs().maxCoeff());
}

TEST(LandmarkBlock, BackSubstitutionSolvesTheFullSystem) {
  RandomProblem p(11);
  p.block.eliminate_landmark();
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  Eigen::VectorXd delta(p.n);
  for (int i = 0; i < p.n; ++i) delta(i) = g(rng);

  double q1_decrease = 0;
  const Eigen::Vector3d dl = p.block.back_substitute(delta, &q1_decrease);
  // For fixed poses, the best landmark step minimises |Jl δl + (Jp Δ + r)|².
  const Eigen::VectorXd rhs = p.Jp * delta + p.r;
  const Eigen::Vector3d expected = -(p.Jl.transpose() * p.Jl).ldlt().solve(p.Jl.transpose() * rhs);
  EXPECT_LT((dl - expected).norm(), 1e-9 * expected.norm());

  // Total model decrease = Q₁ part + reduced part (computed from H, b as the optimiser does).
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p.n, p.n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(p.n);
  p.block.add_to_reduced_system(H, b);
  const double reduced_decrease = -(delta.dot(b) + 0.5 * delta.dot(H * delta));
  const double full_decrease = 0.5 * p.r.squaredNorm() - 0.5 * (p.Jl * dl + rhs).squaredNorm();
  EXPECT_NEAR(q1_decrease + reduced_decrease, full_decrease, 1e-9 * std::abs(full_decrease));
}

TEST(LandmarkBlock, FloatMatchesDouble) {
  RandomProblem p(5);
  LandmarkBlock<float> f;
  // Rebuild the same block in float through the stacked matrices.
  f.reset(p.offsets, 2 * p.num_obs);
  for (int o = 0; o < p.num_obs; ++o) {
    const int host_slot = o == 0 ? -1 : 0;
    const int target_slot = o == 0 ? -1 : 1 + (o - 1) % 4;
    Eigen::Matrix<float, 2, 6> Jh = Eigen::Matrix<float, 2, 6>::Zero();
    Eigen::Matrix<float, 2, 6> Jt = Eigen::Matrix<float, 2, 6>::Zero();
    if (target_slot >= 0) {
      // Jp holds host + target summed only where slots coincide, which they never do here.
      Jh = p.Jp.block<2, 6>(2 * o, p.offsets[host_slot]).cast<float>();
      Jt = p.Jp.block<2, 6>(2 * o, p.offsets[target_slot]).cast<float>();
    }
    f.set_observation_rows(2 * o, host_slot, Jh, target_slot, Jt, p.Jl.middleRows<2>(2 * o).cast<float>(),
                           p.r.segment<2>(2 * o).cast<float>());
  }
  p.block.eliminate_landmark();
  f.eliminate_landmark();
  Eigen::MatrixXd Hd = Eigen::MatrixXd::Zero(p.n, p.n);
  Eigen::VectorXd bd = Eigen::VectorXd::Zero(p.n);
  Eigen::MatrixXf Hf = Eigen::MatrixXf::Zero(p.n, p.n);
  Eigen::VectorXf bf = Eigen::VectorXf::Zero(p.n);
  p.block.add_to_reduced_system(Hd, bd);
  f.add_to_reduced_system(Hf, bf);
  EXPECT_LT((Hf.cast<double>() - Hd).cwiseAbs().maxCoeff(), 1e-4 * Hd.cwiseAbs().maxCoeff());  // float rounding
}

}  // namespace
}  // namespace vkvio::backend
