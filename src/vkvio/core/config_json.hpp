// SPDX-License-Identifier: BSD-3-Clause
// Reading Basalt's config files (cereal JSON: {"value0": {"config.<field>": value, ...}}), shared
// by the frontend and backend config loaders so both report bad files and keys the same way.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace vkvio {

/// Parses `path` and returns its "value0" object. Throws vkvio::Error naming the file when it
/// cannot be opened (`what` says which kind of file was expected), is not JSON, or lacks "value0".
nlohmann::json read_basalt_config_values(const std::filesystem::path& path, std::string_view what);

/// One "config.*" entry with typed reads; a wrong type throws vkvio::Error naming file and key.
class ConfigField {
 public:
  ConfigField(const std::string& file, const std::string& key, const nlohmann::json& value);

  [[nodiscard]] const std::string& where() const { return where_; }  ///< `file: value0."key"`
  [[nodiscard]] int as_int() const;
  [[nodiscard]] double as_number() const;
  [[nodiscard]] bool as_bool() const;
  [[nodiscard]] std::string as_string() const;

 private:
  std::string where_;
  const nlohmann::json& value_;
};

/// Runs `validate` and rethrows its vkvio::Error with `file` in front of the message.
void validate_config_file(const std::string& file, const std::function<void()>& validate);

/// Hands the loader's warnings to the caller's list, or prints them to stderr when it has none.
void report_config_warnings(const std::vector<std::string>& warnings, std::vector<std::string>* warnings_out);

}  // namespace vkvio
