// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/marginalization.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <Eigen/LU>
#include <cstring>
#include <random>

namespace vkvio::backend {
namespace {

TEST(Marginalization, SqrtPriorEqualsSchurComplementInInformationForm) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  const int rows = 60;
  const int n = 21;
  Eigen::MatrixXd stacked(rows, n + 1);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j <= n; ++j) stacked(i, j) = g(rng);
  }
  // Marginalise a scattered set of columns (as a keyframe pose plus a state's velocity/biases).
  const std::vector<int> marg{0, 1, 2, 3, 4, 5, 12, 13, 14, 15, 16, 17, 18, 19, 20};
  const std::vector<int> keep{6, 7, 8, 9, 10, 11};
  const SqrtPrior<double> prior = marginalize_sqrt<double>(stacked, marg, keep);

  const Eigen::MatrixXd J = stacked.leftCols(n);
  const Eigen::VectorXd r = stacked.col(n);
  const auto select = [](const Eigen::MatrixXd& M, const std::vector<int>& ri, const std::vector<int>& ci) {
    Eigen::MatrixXd out(ri.size(), ci.size());
    for (std::size_t i = 0; i < ri.size(); ++i) {
      for (std::size_t j = 0; j < ci.size(); ++j) out(i, j) = M(ri[i], ci[j]);
    }
    return out;
  };
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::VectorXd b_full = J.transpose() * r;
  Eigen::VectorXd bm(marg.size());
  Eigen::VectorXd bk(keep.size());
  for (std::size_t i = 0; i < marg.size(); ++i) bm(i) = b_full(marg[i]);
  for (std::size_t i = 0; i < keep.size(); ++i) bk(i) = b_full(keep[i]);
  const Eigen::MatrixXd Hmm_inv = select(H, marg, marg).inverse();
  const Eigen::MatrixXd Hkm = select(H, keep, marg);
  const Eigen::MatrixXd H_schur = select(H, keep, keep) - Hkm * Hmm_inv * Hkm.transpose();
  const Eigen::VectorXd b_schur = bk - Hkm * Hmm_inv * bm;

  EXPECT_LE(prior.J.rows(), static_cast<Eigen::Index>(keep.size()));
  EXPECT_LT((prior.J.transpose() * prior.J - H_schur).cwiseAbs().maxCoeff(), 1e-9 * H_schur.cwiseAbs().maxCoeff());
  EXPECT_LT((prior.J.transpose() * prior.r - b_schur).cwiseAbs().maxCoeff(), 1e-9 * b_schur.cwiseAbs().maxCoeff());
}

TEST(Marginalization, RankDeficientMarginalisedBlockIsSkipped) {
  // A marginalised column that no row constrains (an unobserved variable) must not poison the prior.
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd stacked = Eigen::MatrixXd::Zero(20, 7);
  for (int i = 0; i < 20; ++i) {
    for (int j = 1; j < 7; ++j) stacked(i, j) = g(rng);
  }
  const SqrtPrior<double> prior = marginalize_sqrt<double>(stacked, {0, 1}, {2, 3, 4, 5});
  EXPECT_TRUE(prior.J.allFinite());
  EXPECT_EQ(prior.J.rows(), 4);
  // Column 0 is empty, so this equals marginalising column 1 alone.
  const SqrtPrior<double> ref = marginalize_sqrt<double>(stacked, {1}, {2, 3, 4, 5});
  EXPECT_LT((prior.J.transpose() * prior.J - ref.J.transpose() * ref.J).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Marginalization, LargeStackIsTheSameBitsForAnyThreadCount) {
  // A keyframe's marginalisation stacks thousands of rows: its reflections run in parallel, in
  // column chunks fixed independently of the thread count.
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.f, 1.f);
  Eigen::MatrixXf stacked(1500, 79);
  for (Eigen::Index i = 0; i < stacked.size(); ++i) stacked.data()[i] = g(rng);
  std::vector<int> marg;
  std::vector<int> keep;
  for (int c = 0; c < 78; ++c) (c >= 30 && c < 45 ? marg : keep).push_back(c);
  const auto run = [&](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    SqrtPrior<float> prior;
    arena.execute([&] { prior = marginalize_sqrt<float>(stacked, marg, keep); });
    return prior;
  };
  const SqrtPrior<float> serial = run(1);
  ASSERT_EQ(serial.J.cols(), 63);
  ASSERT_GT(serial.J.cwiseAbs().sum(), 0.f);
  for (const int threads : {2, 5}) {
    const SqrtPrior<float> parallel = run(threads);
    ASSERT_EQ(parallel.J.rows(), serial.J.rows()) << threads << " threads";
    EXPECT_EQ(
        std::memcmp(parallel.J.data(), serial.J.data(), sizeof(float) * static_cast<std::size_t>(serial.J.size())), 0)
        << threads << " threads";
    EXPECT_EQ(
        std::memcmp(parallel.r.data(), serial.r.data(), sizeof(float) * static_cast<std::size_t>(serial.r.size())), 0)
        << threads << " threads";
  }
}

}  // namespace
}  // namespace vkvio::backend
