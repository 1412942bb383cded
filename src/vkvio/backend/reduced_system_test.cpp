// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reduced_system.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

namespace vkvio::backend {
namespace {

constexpr int kSystemSize = 6 * 10 + 15;  // ten poses, then a state whose pose part is a slot too

/// Random eliminated landmark blocks over random subsets of the pose slots, as a window gives them
/// (some blocks without pose rows, some with too few rows to contribute).
std::vector<LandmarkBlock<float>> random_blocks(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  std::vector<int> slots(11);
  std::iota(slots.begin(), slots.end(), 0);
  std::vector<LandmarkBlock<float>> blocks(static_cast<std::size_t>(count));
  for (auto& block : blocks) {
    std::shuffle(slots.begin(), slots.end(), rng);
    const int k = static_cast<int>(rng() % 6);  // 0..5 pose slots
    std::vector<int> offsets;
    for (int i = 0; i < k; ++i) offsets.push_back(6 * slots[static_cast<std::size_t>(i)]);
    const int num_obs = 1 + static_cast<int>(rng() % 8);
    block.reset(offsets, 2 * num_obs);
    for (int o = 0; o < num_obs; ++o) {
      Eigen::Matrix<float, 2, 6> Jh, Jt;
      Eigen::Matrix<float, 2, 3> Jl;
      Eigen::Vector2f r;
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 6; ++j) {
          Jh(i, j) = g(rng);
          Jt(i, j) = g(rng);
        }
        for (int j = 0; j < 3; ++j) Jl(i, j) = g(rng);
        r(i) = g(rng);
      }
      const bool own = k < 2 || o == 0;  // the host's own observation has no pose rows
      block.set_observation_rows(2 * o, own ? -1 : 0, Jh, own ? -1 : 1 + o % (k - 1), Jt, Jl, r);
    }
    block.eliminate_landmark();
  }
  return blocks;
}

bool same_bits(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(ReducedSystem, ParallelSumIsBitIdenticalToTheSerialLoopForAnyThreadCount) {
  const std::vector<LandmarkBlock<float>> blocks = random_blocks(3, 300);
  Eigen::MatrixXf H_serial = Eigen::MatrixXf::Zero(kSystemSize, kSystemSize);
  Eigen::VectorXf b_serial = Eigen::VectorXf::Zero(kSystemSize);
  for (const auto& block : blocks) block.add_to_reduced_system(H_serial, b_serial);
  ASSERT_GT(H_serial.cwiseAbs().sum(), 0.f);

  for (const int threads : {1, 2, 7}) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    Eigen::MatrixXf H = Eigen::MatrixXf::Zero(kSystemSize, kSystemSize);
    Eigen::VectorXf b = Eigen::VectorXf::Zero(kSystemSize);
    arena.execute([&] { add_blocks_to_reduced_system(blocks, H, b); });
    EXPECT_TRUE(same_bits(H, H_serial)) << threads << " threads: max difference "
                                        << (H - H_serial).cwiseAbs().maxCoeff();
    EXPECT_TRUE(same_bits(b, b_serial)) << threads << " threads";
  }
}

TEST(ReducedSystem, AddsOntoWhatIsAlreadyThere) {
  const std::vector<LandmarkBlock<float>> blocks = random_blocks(5, 40);
  Eigen::MatrixXf H0 = Eigen::MatrixXf::Identity(kSystemSize, kSystemSize);  // symmetric, as required
  Eigen::VectorXf b0 = Eigen::VectorXf::Ones(kSystemSize);
  Eigen::MatrixXf H_serial = H0;
  Eigen::VectorXf b_serial = b0;
  for (const auto& block : blocks) block.add_to_reduced_system(H_serial, b_serial);
  add_blocks_to_reduced_system(blocks, H0, b0);
  EXPECT_TRUE(same_bits(H0, H_serial));
  EXPECT_TRUE(same_bits(b0, b_serial));
}

}  // namespace
}  // namespace vkvio::backend
