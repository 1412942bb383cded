// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/text_table.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

constexpr std::size_t kMaxQuotedChars = 120;                    // keeps the one-line error readable
constexpr int64_t kMaxTimestampStepNs = 1'000'000'000'000'000;  // 11.6 days

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string quoted(std::string_view text) {
  if (text.size() <= kMaxQuotedChars) return fmt::format("'{}'", text);
  return fmt::format("'{}…'", text.substr(0, kMaxQuotedChars));
}

void split(std::string_view text, char separator, std::vector<std::string_view>& fields_out) {
  fields_out.clear();
  if (separator == ' ') {
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
      if (i >= text.size()) break;
      const std::size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
      fields_out.push_back(text.substr(start, i - start));
    }
    return;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    fields_out.push_back(
        trim(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  // A trailing separator ("a,b,") is tolerated: it adds no field.
  if (fields_out.size() > 1 && fields_out.back().empty()) fields_out.pop_back();
}

}  // namespace

std::string TextLine::where() const {
  return fmt::format("{}:{}", path != nullptr ? path->string() : "?", line_number);
}

std::string TextLine::column_name(std::size_t index) const {
  if (column_names != nullptr && index < column_names->size() && !(*column_names)[index].empty()) {
    return fmt::format("field {} ({})", index + 1, (*column_names)[index]);
  }
  return fmt::format("field {}", index + 1);
}

void TextLine::fail(std::string_view message) const { throw make_error("{}: {}: {}", where(), message, quoted(text)); }

void TextLine::require_fields(std::size_t min_fields, std::string_view what) const {
  if (fields.size() < min_fields) {
    fail(fmt::format("has {} fields, expected at least {} ({})", fields.size(), min_fields, what));
  }
}

double TextLine::as_double(std::size_t index) const {
  VKVIO_ENSURE(index < fields.size(), "field {} of {}", index, fields.size());
  const std::string_view field = fields[index];
  double value = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(value)) {
    fail(fmt::format("{} = '{}' is not a finite number", column_name(index), field));
  }
  return value;
}

int64_t TextLine::as_int64(std::size_t index) const {
  VKVIO_ENSURE(index < fields.size(), "field {} of {}", index, fields.size());
  const std::string_view field = fields[index];
  int64_t value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) {
    fail(fmt::format("{} = '{}' is not an integer", column_name(index), field));
  }
  return value;
}

int64_t TextLine::as_timestamp_ns(std::size_t index) const {
  VKVIO_ENSURE(index < fields.size(), "field {} of {}", index, fields.size());
  const std::string_view field = fields[index];
  const std::size_t dot = field.find('.');
  const std::string_view integer_part = field.substr(0, dot);
  int64_t value = 0;
  const auto [end, ec] = std::from_chars(integer_part.data(), integer_part.data() + integer_part.size(), value);
  bool ok = ec == std::errc() && end == integer_part.data() + integer_part.size() && !integer_part.empty();
  bool zero_fraction = true;
  if (ok && dot != std::string_view::npos) {
    // Some tools write "1403715274312143104.0000000000": a zero fraction is still integer ns.
    for (const char c : field.substr(dot + 1)) {
      ok = ok && c >= '0' && c <= '9';
      zero_fraction = zero_fraction && c == '0';
    }
  }
  if (!ok) fail(fmt::format("{} = '{}' is not an integer timestamp in nanoseconds", column_name(index), field));
  if (!zero_fraction) {
    // "1403715273.262142976" is seconds: read as ns it would be 1.4 s, silently off by 1e9.
    fail(fmt::format("{} = '{}' has a fraction: timestamps must be integer nanoseconds (in seconds? multiply by 1e9)",
                     column_name(index), field));
  }
  if (value < 0)
    fail(fmt::format("{} = '{}' is negative: timestamps must be nanoseconds >= 0", column_name(index), field));
  return value;
}

void for_each_line(const std::filesystem::path& path, char separator,
                   const std::function<void(const TextLine&)>& on_line) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw make_error("{}: file not found", path.string());
  if (!std::filesystem::is_regular_file(path, ec)) throw make_error("{}: is not a regular file", path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw make_error("{}: cannot open for reading", path.string());

  std::vector<std::string> column_names;
  bool header_seen = false;
  std::string buffer;
  TextLine line;
  line.path = &path;
  line.column_names = &column_names;
  std::size_t line_number = 0;
  while (std::getline(in, buffer)) {
    ++line_number;
    std::string_view text = buffer;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    const std::string_view trimmed = trim(text);
    if (trimmed.empty()) continue;
    if (trimmed.front() == '#') {
      if (!header_seen) {
        header_seen = true;
        split(trimmed.substr(1), separator, line.fields);
        for (const auto field : line.fields) column_names.emplace_back(trim(field));
      }
      continue;
    }
    line.line_number = line_number;
    line.text = text;
    split(trimmed, separator, line.fields);
    on_line(line);
  }
  if (in.bad()) throw make_error("{}: read error after line {}", path.string(), line_number);
}

void check_strictly_increasing(const TextLine& line, std::string_view what, int64_t t_ns, int64_t previous_t_ns,
                               std::size_t previous_line) {
  if (previous_line == 0) return;
  if (t_ns > previous_t_ns) {
    // No recording pauses for 11 days between two lines: such a jump is a line in other units
    // (seconds or µs among nanoseconds) that happens to keep the order.
    if (t_ns - previous_t_ns > kMaxTimestampStepNs) {
      line.fail(
          fmt::format("{} timestamp {} is {:.3g} s after the previous one {} (line {}): the lines mix time units "
                      "(timestamps must be integer nanoseconds)",
                      what, t_ns, static_cast<double>(t_ns - previous_t_ns) * 1e-9, previous_t_ns, previous_line));
    }
    return;
  }
  if (t_ns == previous_t_ns) {
    line.fail(fmt::format("duplicate {} timestamp {} (also on line {})", what, t_ns, previous_line));
  }
  line.fail(fmt::format("{} timestamp {} is before the previous one {} (line {}); timestamps must increase", what, t_ns,
                        previous_t_ns, previous_line));
}

}  // namespace vkvio::io
