// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reduced_system.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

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

TEST(ReducedSystem, PlanOverEverySlotRecordedInAnyOrderGivesTheSameBits) {
  // As the optimiser uses it: every pose slot of the window (also ones no block touches), the
  // blocks recorded concurrently, in whatever order the linearisation's tasks finish.
  const std::vector<LandmarkBlock<float>> blocks = random_blocks(11, 200);
  Eigen::MatrixXf H_serial = Eigen::MatrixXf::Zero(kSystemSize, kSystemSize);
  Eigen::VectorXf b_serial = Eigen::VectorXf::Zero(kSystemSize);
  for (const auto& block : blocks) block.add_to_reduced_system(H_serial, b_serial);
  std::vector<int> slots;
  for (int s = 0; s <= 11; ++s) slots.push_back(6 * s);  // slot 11 (offset 66) is in no block
  ReductionPlan plan;
  plan.reset(slots, kSystemSize, blocks.size());
  std::vector<std::size_t> order(blocks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937(4));
  for (const std::size_t i : order) plan.record(i, blocks[i]);
  ASSERT_EQ(plan.pairs().size(), 12u * 13u / 2u);
  Eigen::MatrixXf H = Eigen::MatrixXf::Zero(kSystemSize, kSystemSize);
  Eigen::VectorXf b = Eigen::VectorXf::Zero(kSystemSize);
  add_blocks_to_reduced_system(blocks, plan, H, b);
  EXPECT_TRUE(same_bits(H, H_serial)) << "max difference " << (H - H_serial).cwiseAbs().maxCoeff();
  EXPECT_TRUE(same_bits(b, b_serial));
}

TEST(ReducedSystem, BlockOutsideThePlansSlotsIsAnErrorNamingTheOffset) {
  const std::vector<LandmarkBlock<float>> blocks = random_blocks(3, 20);
  ReductionPlan plan;
  plan.reset({0, 6}, kSystemSize, blocks.size());
  std::size_t outside = blocks.size();
  for (std::size_t i = 0; i < blocks.size() && outside == blocks.size(); ++i) {
    for (const int offset : blocks[i].pose_offsets()) {
      if (offset > 6 && blocks[i].contributes_to_reduced_system()) outside = i;
    }
  }
  ASSERT_LT(outside, blocks.size());
  try {
    plan.record(outside, blocks[outside]);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("is not a slot of the reduced system"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plan.reset({6, 0}, kSystemSize, 1), std::exception);                // descending
  EXPECT_THROW(plan.reset({0, kSystemSize - 3}, kSystemSize, 1), std::exception);  // past the end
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

/// The blocks made inside the pass (copied in from `made`, chunk by chunk, as the landmark passes
/// make them) and summed into H and b by the same region's pair tasks. The chunk that starts at
/// block `failing_chunk_first` fails, as a maker's error would.
void streaming_sum(const std::vector<LandmarkBlock<float>>& made, int threads, Eigen::MatrixXf& H, Eigen::VectorXf& b,
                   std::size_t failing_chunk_first = SIZE_MAX) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  std::vector<int> slots;
  for (int s = 0; s <= 11; ++s) slots.push_back(6 * s);
  ReductionPlan plan;
  plan.reset(slots, kSystemSize, made.size());
  std::vector<LandmarkBlock<float>> blocks(made.size());
  StreamingReduction<float> pass;
  pass.begin(made.size(), &blocks, &plan, &H, &b);
  arena.execute([&] {
    run_on_arena_threads([&] {
      std::size_t first = 0;
      std::size_t last = 0;
      while (pass.claim_chunk(&first, &last)) {
        if (first == failing_chunk_first) {
          pass.abort();
          throw std::runtime_error("chunk failed");
        }
        for (std::size_t i = first; i != last; ++i) {
          blocks[i] = made[i];
          plan.record(i, blocks[i]);
        }
        pass.chunk_done(first);
      }
      pass.reduce();
    });
  });
}

TEST(ReducedSystem, StreamingSumInsideTheMakingPassIsBitIdenticalToTheSerialLoop) {
  const std::vector<LandmarkBlock<float>> made = random_blocks(17, 301);  // a last chunk of one block
  Eigen::MatrixXf H_serial = Eigen::MatrixXf::Zero(kSystemSize, kSystemSize);
  Eigen::VectorXf b_serial = Eigen::VectorXf::Zero(kSystemSize);
  for (const auto& block : made) block.add_to_reduced_system(H_serial, b_serial);
  ASSERT_GT(H_serial.cwiseAbs().sum(), 0.f);
  for (const int threads : {1, 2, 5}) {
    Eigen::MatrixXf H = Eigen::MatrixXf::Zero(kSystemSize, kSystemSize);
    Eigen::VectorXf b = Eigen::VectorXf::Zero(kSystemSize);
    streaming_sum(made, threads, H, b);
    EXPECT_TRUE(same_bits(H, H_serial)) << threads << " threads: max difference "
                                        << (H - H_serial).cwiseAbs().maxCoeff();
    EXPECT_TRUE(same_bits(b, b_serial)) << threads << " threads";
  }
}

TEST(ReducedSystem, StreamingSumStopsWhenAChunkFailsAndTheErrorReachesTheCaller) {
  // A maker's error must not leave the pair tasks waiting for its chunk (a hang).
  const std::vector<LandmarkBlock<float>> made = random_blocks(19, 120);
  for (const int threads : {1, 3}) {
    Eigen::MatrixXf H = Eigen::MatrixXf::Zero(kSystemSize, kSystemSize);
    Eigen::VectorXf b = Eigen::VectorXf::Zero(kSystemSize);
    EXPECT_THROW(streaming_sum(made, threads, H, b, 40), std::runtime_error) << threads << " threads";
  }
}

}  // namespace
}  // namespace vkvio::backend
