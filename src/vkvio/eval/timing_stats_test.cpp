// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/timing_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

namespace vkvio::eval {
namespace {

TEST(TimingStats, HandComputedFourValues) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  const TimingStats s = TimingStats::from(v);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population: (2.25+0.25+0.25+2.25)/4
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p99, 3.97);  // rank 0.99·3 = 2.97 → 3 + 0.97·(4 − 3)
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(TimingStats, LeavesOutNonFiniteValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> v{nan, 5.0, std::numeric_limits<double>::infinity(), 7.0};
  const TimingStats s = TimingStats::from(v);
  EXPECT_EQ(s.count, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 6.0);
  EXPECT_DOUBLE_EQ(s.median, 6.0);
}

TEST(TimingStats, EmptyIsAllZeroAndJsonNull) {
  const TimingStats s = TimingStats::from(std::vector<double>{});
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.mean, 0.0);
  const nlohmann::json j = to_json(s);
  EXPECT_TRUE(j["mean"].is_null());
  EXPECT_EQ(j["count"], 0);
}

TEST(TimingStats, P99OfHundredValuesInterpolates) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  // rank 0.99 · 99 = 98.01 → 99 + 0.01 · (100 − 99)
  EXPECT_NEAR(TimingStats::from(v).p99, 99.01, 1e-12);
  EXPECT_NEAR(percentile(v, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(percentile(v, 100.0), 100.0, 1e-12);
}

TEST(TimingStats, JsonRoundTrip) {
  const std::vector<double> v{0.5, 1.5, 9.0};
  const TimingStats s = TimingStats::from(v);
  const TimingStats r = timing_stats_from_json(to_json(s), "test");
  EXPECT_EQ(r.count, s.count);
  EXPECT_DOUBLE_EQ(r.mean, s.mean);
  EXPECT_DOUBLE_EQ(r.std, s.std);
  EXPECT_DOUBLE_EQ(r.p99, s.p99);
  EXPECT_DOUBLE_EQ(r.max, s.max);
}

}  // namespace
}  // namespace vkvio::eval
