// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/core/config_json.hpp"

#include <fmt/core.h>

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "vkvio/core/error.hpp"

namespace vkvio {

nlohmann::json read_basalt_config_values(const std::filesystem::path& path, std::string_view what) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw make_error("{}: cannot open {}", file, what);
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw make_error("{}: not valid JSON ({})", file, e.what());
  }
  if (!root.is_object() || !root.contains("value0") || !root["value0"].is_object()) {
    throw make_error("{}: expected a top-level object \"value0\" holding the \"config.*\" keys (Basalt's layout)",
                     file);
  }
  const nlohmann::json& values = root["value0"];
  // A file of the other kind parses as a config with no known key and would run silently on
  // the defaults: a calibration (Basalt's JSON) given as --config is refused naming what it is.
  bool has_config_key = false;
  for (const auto& [key, value] : values.items()) has_config_key = has_config_key || key.rfind("config.", 0) == 0;
  if (!has_config_key && (values.contains("intrinsics") || values.contains("T_imu_cam"))) {
    throw make_error(
        "{}: this is a camera calibration (value0.intrinsics, value0.T_imu_cam), not a config of "
        "\"config.*\" keys: give it as --calib",
        file);
  }
  return std::move(root["value0"]);
}

ConfigField::ConfigField(const std::string& file, const std::string& key, const nlohmann::json& value)
    : where_(fmt::format("{}: value0.\"{}\"", file, key)), value_(value) {}

int ConfigField::as_int() const {
  if (!value_.is_number_integer()) throw make_error("{} = {} must be an integer", where_, value_.dump());
  // get<int>() of 4294967299 wraps to 3: a wrong setting that looks like a right one.
  const bool fits = value_.is_number_unsigned()
                        ? value_.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<int>::max())
                        : value_.get<int64_t>() >= std::numeric_limits<int>::min() &&
                              value_.get<int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) throw make_error("{} = {} is out of range for an integer", where_, value_.dump());
  return value_.get<int>();
}

double ConfigField::as_number() const {
  if (!value_.is_number()) throw make_error("{} = {} must be a number", where_, value_.dump());
  return value_.get<double>();
}

bool ConfigField::as_bool() const {
  if (!value_.is_boolean()) throw make_error("{} = {} must be true or false", where_, value_.dump());
  return value_.get<bool>();
}

std::string ConfigField::as_string() const {
  if (!value_.is_string()) throw make_error("{} = {} must be a string", where_, value_.dump());
  return value_.get<std::string>();
}

void validate_config_file(const std::string& file, const std::function<void()>& validate) {
  try {
    validate();
  } catch (const Error& e) {
    throw make_error("{}: {}", file, e.what());
  }
}

void report_config_warnings(const std::vector<std::string>& warnings, std::vector<std::string>* warnings_out) {
  if (warnings_out != nullptr) {
    warnings_out->insert(warnings_out->end(), warnings.begin(), warnings.end());
  } else {
    for (const std::string& w : warnings) fmt::print(stderr, "warning: {}\n", w);
  }
}

}  // namespace vkvio
