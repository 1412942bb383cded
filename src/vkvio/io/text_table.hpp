// SPDX-License-Identifier: BSD-3-Clause
// Line-oriented reading of the dataset text files (EuRoC/ASL CSV, KITTI timestamps and calib
// files) with errors that name the file, the 1-based line number and the offending text.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace vkvio::io {

/// One data line of a text table, split into trimmed fields.
struct TextLine {
  const std::filesystem::path* path = nullptr;
  std::size_t line_number = 0;  ///< 1-based, counting comment and blank lines
  std::string_view text;        ///< the whole line without its end-of-line characters
  std::vector<std::string_view> fields;
  const std::vector<std::string>* column_names = nullptr;  ///< from the '#' header, may be empty

  /// "file:line" for error messages.
  [[nodiscard]] std::string where() const;
  /// The name of column `index` from the header comment, or "field <index+1>".
  [[nodiscard]] std::string column_name(std::size_t index) const;
  /// Throws unless the line has at least `min_fields` fields (`what` says what they are).
  void require_fields(std::size_t min_fields, std::string_view what) const;
  [[nodiscard]] double as_double(std::size_t index) const;
  [[nodiscard]] int64_t as_int64(std::size_t index) const;
  /// A nanosecond timestamp: an integer ≥ 0, optionally followed by a zero fraction ("…104.0000").
  /// A non-zero fraction ("1403715273.262142976": seconds) or a negative value throws.
  [[nodiscard]] int64_t as_timestamp_ns(std::size_t index) const;
  /// Throws an error "file:line: <message>: '<line text>'".
  [[noreturn]] void fail(std::string_view message) const;
};

/// Reads `path` line by line. Lines starting with '#' and blank lines are skipped; the first '#'
/// line gives the column names. Fields are split at `separator` (',' for CSV) or, when
/// `separator` is ' ', at runs of spaces and tabs. Throws vkvio::Error when the file cannot be read.
void for_each_line(const std::filesystem::path& path, char separator,
                   const std::function<void(const TextLine&)>& on_line);

/// Throws "file:line: <what> timestamp T is not after the previous one P (line L)" unless
/// t_ns > previous_t_ns; `previous_line` 0 means there is no previous timestamp.
void check_strictly_increasing(const TextLine& line, std::string_view what, int64_t t_ns, int64_t previous_t_ns,
                               std::size_t previous_line);

}  // namespace vkvio::io
