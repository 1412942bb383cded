// SPDX-License-Identifier: BSD-3-Clause
// `vkvio view RUN_DIR|FILE.mcap`: replays a finished run (its run directory, or an MCAP file such
// as `vkvio run --export mcap` writes) on the viewer's web page and to Foxglove Studio
// (vkvio/viewer/view_replay.hpp; docs/viewer.md). Exit status: 0 done; 1 error; 130/143/129 ended
// by a signal (the usual way to leave it when it keeps serving after the replay).
#include <fmt/core.h>

#include <memory>
#include <string>

#include "commands.hpp"
#include "stop_signals.hpp"
#include "view_cli.hpp"
#include "vkvio/viewer/view_replay.hpp"

namespace vkvio::app {
namespace {

struct ViewArgs {
  std::string input;
  std::string port;
  std::string host = "127.0.0.1";
  double rate = 1.0;
  bool once = false;
};

void view(const ViewArgs& args) {
  const StopSignals signals;
  viewer::ReplayOptions options;
  options.view.transport.host = args.host;
  options.view.transport.port = parse_port("--port", args.port);
  options.view.transport.web_root = viewer::default_web_root();
  options.rate = args.rate;
  options.exit_at_end = args.once;
  options.stop = signals.flag();
  options.on_status = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
  options.on_warning = [](const std::string& line) { fmt::print(stderr, "warning: {}\n", line); };
  viewer::replay(args.input, options);
  if (signals.stop_requested()) signals.exit_interrupted("the replay");
}

}  // namespace

void register_view_command(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand("view", "Replay a run directory or an MCAP file on the live viewer (docs/viewer.md)");
  cmd->add_option("input", args->input, "run directory (vkvio run --out) or .mcap file (vkvio run --export mcap)")
      ->required();
  cmd->add_option("--port", args->port, "TCP port of the page and the Foxglove WebSocket (default 8765; 0: any free)");
  cmd->add_option("--host", args->host,
                  "address to listen on (default loopback only; 0.0.0.0 lets other machines connect)")
      ->capture_default_str();
  cmd->add_option("--rate", args->rate, "speed factor of the replay (0 = as fast as possible)")->capture_default_str();
  cmd->add_flag("--once", args->once, "exit when the replay ends (default: keep serving the last state until Ctrl-C)");
  cmd->callback([args] { view(*args); });
}

}  // namespace vkvio::app
