// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/timing_stats.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

std::vector<double> finite_sorted(std::span<const double> values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (const double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  std::sort(v.begin(), v.end());
  return v;
}

double percentile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double rank = std::clamp(q, 0.0, 100.0) / 100.0 * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = rank - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

}  // namespace

double percentile(std::span<const double> values, double q) { return percentile_of_sorted(finite_sorted(values), q); }

TimingStats TimingStats::from(std::span<const double> values) {
  const std::vector<double> sorted = finite_sorted(values);
  TimingStats s;
  s.count = sorted.size();
  if (sorted.empty()) return s;
  double sum = 0.0;
  for (const double x : sorted) sum += x;
  s.mean = sum / static_cast<double>(s.count);
  double sq = 0.0;
  for (const double x : sorted) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / static_cast<double>(s.count));
  s.median = percentile_of_sorted(sorted, 50.0);
  s.p99 = percentile_of_sorted(sorted, 99.0);
  s.min = sorted.front();
  s.max = sorted.back();
  return s;
}

nlohmann::json to_json(const TimingStats& stats) {
  nlohmann::json j;
  j["count"] = stats.count;
  const auto value = [&](double x) { return stats.count == 0 ? nlohmann::json(nullptr) : nlohmann::json(x); };
  j["mean"] = value(stats.mean);
  j["std"] = value(stats.std);
  j["median"] = value(stats.median);
  j["p99"] = value(stats.p99);
  j["min"] = value(stats.min);
  j["max"] = value(stats.max);
  return j;
}

TimingStats timing_stats_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw make_error("{}: expected an object of timing statistics", where);
  TimingStats s;
  const auto number = [&](const char* key) -> double {
    if (!j.contains(key) || j[key].is_null()) return 0.0;
    if (!j[key].is_number()) throw make_error("{}.{}: expected a number, found {}", where, key, j[key].dump());
    return j[key].get<double>();
  };
  s.count = static_cast<std::size_t>(number("count"));
  s.mean = number("mean");
  s.std = number("std");
  s.median = number("median");
  s.p99 = number("p99");
  s.min = number("min");
  s.max = number("max");
  return s;
}

}  // namespace vkvio::eval
