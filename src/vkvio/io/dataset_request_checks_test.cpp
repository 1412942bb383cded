// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_request_checks.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

std::string error_of(const std::vector<int64_t>& stamps_ns) {
  try {
    check_stamps_in_order("x.db3", "/imu0", stamps_ns, false);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(CheckStampsInOrder, AcceptsRisingStampsAndRepeats) {
  EXPECT_EQ(error_of({}), "no error");
  EXPECT_EQ(error_of({5, 10, 10, 5, 20}), "no error") << "a repeat of an earlier stamp is a stored-twice message";
}

TEST(CheckStampsInOrder, NamesTheMessageAndTheGapOfAStampGoingBack) {
  const std::string error = error_of({1'000'000'000, 3'500'000'000, 2'000'000'000});
  EXPECT_NE(error.find("x.db3: /imu0 goes back in time at its message 2"), std::string::npos) << error;
  EXPECT_NE(error.find("1.500000 s before"), std::string::npos) << error;
}

// A ROS 2 bag's receive stamps are any int64 from SQLite: the gap of the most distant two must not
// overflow (UBSan halts the ASan build's run on a signed overflow).
TEST(CheckStampsInOrder, TheGapOfExtremeStampsDoesNotOverflow) {
  const std::string error = error_of({std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min()});
  EXPECT_NE(error.find("goes back in time at its message 1"), std::string::npos) << error;
  EXPECT_NE(error.find("18446744073.7095"), std::string::npos) << error;
}

}  // namespace
}  // namespace vkvio::io
