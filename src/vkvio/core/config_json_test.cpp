// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/core/config_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "vkvio/core/error.hpp"

namespace vkvio {
namespace {

std::string as_int_error(const nlohmann::json& value) {
  try {
    (void)ConfigField("config.json", "config.optical_flow_levels", value).as_int();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigField, IntegersBeyondIntAreErrorsNotWrappedValues) {
  // Found by fuzzing: 4294967299 read as int was 3, a plausible level count.
  EXPECT_EQ(ConfigField("config.json", "k", nlohmann::json(3)).as_int(), 3);
  EXPECT_EQ(ConfigField("config.json", "k", nlohmann::json(-2147483648LL)).as_int(), -2147483648LL);
  for (const auto& value : {nlohmann::json(4294967299ULL), nlohmann::json(2147483648LL), nlohmann::json(-2147483649LL),
                            nlohmann::json(18446744073709551615ULL)}) {
    const std::string error = as_int_error(value);
    EXPECT_NE(error.find("config.optical_flow_levels"), std::string::npos) << error;
    EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace vkvio
