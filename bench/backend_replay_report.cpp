// SPDX-License-Identifier: BSD-3-Clause
#include "backend_replay_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "vkvio/core/error.hpp"

namespace vkvio::bench {

Stat Stat::of(std::vector<double> v) {
  Stat s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
  s.max = v.back();
  return s;
}

std::vector<std::pair<const char*, double>> phases_of(const backend::FramePhaseTimes& t) {
  return {{"prepare", t.prepare_ms},
          {"triangulate", t.triangulate_ms},
          {"opt.linearize", t.optimize.linearize_ms},
          {"opt.reduce", t.optimize.reduce_ms},
          {"opt.reduce_dense", t.optimize.reduce_dense_ms},
          {"opt.solve", t.optimize.solve_ms},
          {"opt.update", t.optimize.update_ms},
          {"opt.backup", t.optimize.backup_ms},
          {"opt.cost", t.optimize.cost_ms},
          {"marg.linearize", t.marginalize_linearize_ms},
          {"marg.stack", t.marginalize_stack_ms},
          {"marg.qr", t.marginalize_qr_ms},
          {"marg.update", t.marginalize_update_ms},
          {"finish", t.finish_ms}};
}

std::vector<std::string> phase_names() {
  std::vector<std::string> names;
  for (const auto& [name, v] : phases_of(backend::FramePhaseTimes{})) names.emplace_back(name);
  names.emplace_back("other");  // add_frame's time outside every timed phase
  return names;
}

nlohmann::json print_slowest_frames(const RunResult& run, const std::vector<std::string>& names, double p99_ms) {
  std::vector<double> sum(names.size(), 0.0);
  double total = 0, iterations = 0, landmarks = 0, window_landmarks = 0, window_obs = 0;
  int count = 0, keyframes = 0, marg_keyframes = 0;
  for (std::size_t f = 0; f < run.add_frame_ms.size() && f < run.phase_ms.size(); ++f) {
    if (run.add_frame_ms[f] < p99_ms) continue;
    ++count;
    total += run.add_frame_ms[f];
    for (std::size_t i = 0; i < names.size(); ++i) sum[i] += run.phase_ms[f][i];
    keyframes += run.kinds[f].keyframe ? 1 : 0;
    marg_keyframes += run.kinds[f].marginalized_keyframe ? 1 : 0;
    iterations += run.kinds[f].iterations;
    landmarks += run.kinds[f].marginalized_landmarks;
    window_landmarks += run.kinds[f].landmarks;
    window_obs += run.kinds[f].observations;
  }
  nlohmann::json j;
  if (count == 0) return j;
  const double c = count;
  double all_iterations = 0, all_landmarks = 0, all_window_obs = 0;
  for (const FrameKind& k : run.kinds) {
    all_iterations += k.iterations;
    all_landmarks += k.marginalized_landmarks;
    all_window_obs += k.observations;
  }
  const double all = static_cast<double>(std::max<std::size_t>(1, run.kinds.size()));
  fmt::print(
      "  slowest {} frames (>= p99): mean {:.3f} ms, {} keyframes, {} marginalised a keyframe, "
      "{:.2f} iterations (all: {:.2f}), {:.0f} landmarks marginalised (all: {:.0f}), window {:.0f} landmarks "
      "{:.0f} observations (all: {:.0f} observations)\n    phases:",
      count, total / c, keyframes, marg_keyframes, iterations / c, all_iterations / all, landmarks / c,
      all_landmarks / all, window_landmarks / c, window_obs / c, all_window_obs / all);
  nlohmann::json pj;
  for (std::size_t i = 0; i < names.size(); ++i) {
    fmt::print(" {} {:.3f}", names[i], sum[i] / c);
    pj[names[i]] = sum[i] / c;
  }
  fmt::print("\n");
  j["frames"] = count;
  j["mean_ms"] = total / c;
  j["keyframes"] = keyframes;
  j["marginalized_keyframes"] = marg_keyframes;
  j["iterations"] = iterations / c;
  j["marginalized_landmarks"] = landmarks / c;
  j["window_observations"] = window_obs / c;
  j["phases_ms"] = pj;
  return j;
}

void write_frames_csv(const std::string& path, const RunResult& run, const std::vector<std::string>& names) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw make_error("--frames {}: cannot open for writing", path);
    out << "frame,wall_ms,cpu_ms,keyframe,marginalized_keyframe,iterations,marginalized_landmarks,landmarks,"
           "observations";
    for (const std::string& n : names) out << ',' << n;
    out << '\n';
    for (std::size_t f = 0; f < run.add_frame_ms.size() && f < run.kinds.size(); ++f) {
      const FrameKind& k = run.kinds[f];
      out << fmt::format("{},{:.4f},{:.4f},{},{},{},{},{},{}", f, run.add_frame_ms[f], run.cpu_ms[f],
                         k.keyframe ? 1 : 0, k.marginalized_keyframe ? 1 : 0, k.iterations, k.marginalized_landmarks,
                         k.landmarks, k.observations);
      for (std::size_t i = 0; i < names.size(); ++i) {
        out << fmt::format(",{:.4f}", f < run.phase_ms.size() && i < run.phase_ms[f].size() ? run.phase_ms[f][i] : 0.0);
      }
      out << '\n';
    }
    if (!out.flush()) throw make_error("--frames {}: write failed", path);
  }
  std::filesystem::rename(tmp, path);
}

/// Amdahl's serial part of each phase from the 1-thread and T-thread means: t(T) = s + p/T gives
/// s = (T t(T) − t(1)) / (T − 1); its share of the T-thread frame time is what caps the scaling.
nlohmann::json print_serial_shares(const std::vector<std::pair<int, std::vector<double>>>& means,
                                   const std::vector<double>& totals) {
  const std::vector<std::string> names = phase_names();
  const std::vector<double>& one = means.front().second;
  nlohmann::json j;
  for (std::size_t k = 1; k < means.size(); ++k) {
    const auto& [threads, m] = means[k];
    const double T = threads;
    if (threads <= 1) continue;
    fmt::print("serial part at {} threads (ms per frame, share of the {:.3f} ms frame):", threads, totals[k]);
    nlohmann::json tj;
    double serial_sum = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double serial = (T * m[i] - one[i]) / (T - 1);
      serial_sum += serial;
      fmt::print(" {} {:.3f} ({:.0f}%)", names[i], serial, 100 * serial / totals[k]);
      tj[names[i]] = serial;
    }
    fmt::print("; all {:.3f} ms ({:.0f}%)\n", serial_sum, 100 * serial_sum / totals[k]);
    j[std::to_string(threads)] = tj;
  }
  return j;
}

}  // namespace vkvio::bench
