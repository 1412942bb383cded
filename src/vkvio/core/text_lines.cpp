// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/core/text_lines.hpp"

#include <fstream>

#include "vkvio/core/error.hpp"

namespace vkvio {

std::string_view trim_blanks(std::string_view s) {
  const auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(
        trim_blanks(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

std::vector<NumberedLine> read_content_lines(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path);
  if (!in) throw make_error("{}: cannot open {}", path.string(), what);
  std::vector<NumberedLine> lines;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string_view t = trim_blanks(line);
    if (t.empty() || t.front() == '#') continue;
    lines.push_back({std::string(t), number});
  }
  if (in.bad()) throw make_error("{}: read error", path.string());
  return lines;
}

}  // namespace vkvio
