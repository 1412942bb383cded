// SPDX-License-Identifier: BSD-3-Clause
// `vkvio eval EST GT`: ATE and RTE of an estimated trajectory against ground truth.
#include <fmt/core.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "vkvio/eval/trajectory_inputs.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::app {
namespace {

struct EvalArgs {
  std::string estimate;
  std::string ground_truth;
  std::string align = "se3";
  std::size_t rte_delta = 6;
  double max_gt_gap_ms = 110.0;
  std::string est_format = "auto";
  std::string gt_format = "auto";
  std::string est_times;
  std::string gt_times;
  bool json = false;
};

void print_text(const eval::TrajectoryEvaluation& e, const std::filesystem::path& est,
                const std::filesystem::path& gt) {
  fmt::print("estimate     {}\n", est.string());
  fmt::print("ground truth {}\n", gt.string());
  fmt::print("ATE ({}-aligned, {} of {} poses; {} outside ground truth, {} in gaps > {:.0f} ms)\n",
             eval::to_string(e.options.alignment), e.ate.count, e.num_estimated, e.skipped_outside, e.skipped_gap,
             static_cast<double>(e.options.max_gt_gap_ns) / 1e6);
  fmt::print("  rmse {:.4f} m   mean {:.4f} m   median {:.4f} m   max {:.4f} m\n", e.ate.rmse, e.ate.mean, e.ate.median,
             e.ate.max);
  if (e.options.alignment == eval::AlignmentMode::Sim3) fmt::print("  scale {:.6f}\n", e.alignment.scale);
  if (e.rte.count == 0) {
    fmt::print("RTE (delta {} frames): no frame pairs {} apart are both associated\n", e.options.rte_delta_frames,
               e.options.rte_delta_frames);
  } else {
    fmt::print("RTE (delta {} frames, {} pairs)\n", e.options.rte_delta_frames, e.rte.count);
    fmt::print("  rmse {:.4f} m   mean {:.4f} m   median {:.4f} m   max {:.4f} m\n", e.rte.rmse, e.rte.mean,
               e.rte.median, e.rte.max);
  }
}

void run_eval(const EvalArgs& args) {
  const std::filesystem::path est_path = eval::find_estimate_file(args.estimate);
  const std::filesystem::path gt_path = eval::find_ground_truth_file(args.ground_truth);
  const auto times = [](const std::string& s) {
    return s.empty() ? std::optional<std::filesystem::path>() : std::filesystem::path(s);
  };
  const io::Trajectory estimate =
      io::read_trajectory(est_path, io::parse_trajectory_format(args.est_format), times(args.est_times));
  const io::Trajectory ground_truth =
      io::read_trajectory(gt_path, io::parse_trajectory_format(args.gt_format), times(args.gt_times));

  eval::TrajectoryEvalOptions options;
  options.alignment = eval::parse_alignment_mode(args.align);
  options.rte_delta_frames = args.rte_delta;
  options.max_gt_gap_ns = static_cast<int64_t>(args.max_gt_gap_ms * 1e6);
  const eval::TrajectoryEvaluation evaluation = eval::evaluate_trajectory(estimate, ground_truth, options);

  if (args.json) {
    nlohmann::json j = eval::to_json(evaluation);
    j["estimate"] = est_path.string();
    j["ground_truth"] = gt_path.string();
    fmt::print("{}\n", j.dump(2));
  } else {
    print_text(evaluation, est_path, gt_path);
  }
}

}  // namespace

void register_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval", "ATE and RTE of an estimated trajectory against ground truth");
  cmd->add_option("EST", args->estimate,
                  "estimated trajectory (TUM, EuRoC CSV or KITTI; a run folder: its trajectory.csv)")
      ->required();
  cmd->add_option("GT", args->ground_truth,
                  "ground truth file, or a EuRoC dataset folder (mav0/state_groundtruth_estimate0/data.csv)")
      ->required();
  cmd->add_option("--align", args->align, "alignment before ATE")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))
      ->capture_default_str();
  cmd->add_option("--rte-delta", args->rte_delta, "RTE frame distance")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-gt-gap-ms", args->max_gt_gap_ms, "do not interpolate ground truth across longer gaps")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--est-format", args->est_format, "format of EST")
      ->check(CLI::IsMember({"auto", "tum", "euroc", "kitti"}))
      ->capture_default_str();
  cmd->add_option("--gt-format", args->gt_format, "format of GT")
      ->check(CLI::IsMember({"auto", "tum", "euroc", "kitti"}))
      ->capture_default_str();
  cmd->add_option("--est-times", args->est_times, "times file (seconds per line) for a KITTI EST")
      ->check(CLI::ExistingFile);
  cmd->add_option("--gt-times", args->gt_times, "times file (seconds per line) for a KITTI GT")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json, "print one JSON object instead of text");
  cmd->callback([args] { run_eval(*args); });
}

}  // namespace vkvio::app
