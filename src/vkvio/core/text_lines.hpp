// SPDX-License-Identifier: BSD-3-Clause
// The small text-file primitives that the trajectory reader (io/) and the run files (eval/) share:
// trimmed content lines with their numbers, and comma splitting.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vkvio {

/// `s` without leading and trailing spaces, tabs and carriage returns.
std::string_view trim_blanks(std::string_view s);

/// The comma-separated cells of `line`, each trimmed ("a,,b" gives three cells, the middle empty).
std::vector<std::string_view> split_commas(std::string_view line);

/// A trimmed line of a text file with its 1-based number in the file, for messages.
struct NumberedLine {
  std::string text;
  std::size_t number = 0;
};

/// The lines of `path` that are neither blank nor '#' comments, trimmed. Throws vkvio::Error
/// naming the file when it cannot be opened (`what` says which kind of file was expected) or read.
std::vector<NumberedLine> read_content_lines(const std::filesystem::path& path, std::string_view what);

}  // namespace vkvio
