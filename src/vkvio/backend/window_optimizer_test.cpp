// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/window_optimizer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace vkvio::backend {
namespace {

SlidingWindow<float> window_with_random_prior(unsigned seed, int rows) {
  SlidingWindow<float> window;
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  window.prior.J.resize(rows, 6 * 2 + 15);
  for (Eigen::Index i = 0; i < window.prior.J.size(); ++i) window.prior.J.data()[i] = g(rng);
  window.prior.r = Eigen::VectorXf::Zero(rows);
  return window;
}

bool same_bits(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(PriorHessian, IsJtJOfTheCurrentPriorAndIsFormedAgainWhenThePriorChanges) {
  SlidingWindow<float> window = window_with_random_prior(1, 30);
  OptimizerWorkspace<float> ws;
  prepare_prior_hessian(window, ws);
  const Eigen::MatrixXf expected = window.prior.J.transpose() * window.prior.J;
  EXPECT_TRUE(same_bits(ws.prior_H, expected));

  // A marginalisation replaces the prior: one changed entry must not leave the old JᵀJ behind.
  window.prior.J(3, 5) += 1.f;
  prepare_prior_hessian(window, ws);
  const Eigen::MatrixXf changed = window.prior.J.transpose() * window.prior.J;
  EXPECT_TRUE(same_bits(ws.prior_H, changed));
  EXPECT_FALSE(same_bits(ws.prior_H, expected));

  // Fewer rows, same columns (a rank-deficient marginalisation).
  window = window_with_random_prior(2, 12);
  prepare_prior_hessian(window, ws);
  EXPECT_TRUE(same_bits(ws.prior_H, window.prior.J.transpose() * window.prior.J));
}

TEST(PriorHessian, KeptWhenThePriorIsTheSame) {
  const SlidingWindow<float> window = window_with_random_prior(3, 27);
  OptimizerWorkspace<float> ws;
  prepare_prior_hessian(window, ws);
  ws.prior_H(0, 0) = 12345.f;  // marks the kept buffer: the same J must not form it again
  prepare_prior_hessian(window, ws);
  EXPECT_EQ(ws.prior_H(0, 0), 12345.f);
}

}  // namespace
}  // namespace vkvio::backend
