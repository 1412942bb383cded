// SPDX-License-Identifier: BSD-3-Clause
#include "commands.hpp"

namespace vkvio::app {

void register_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Describe a dataset: frames, cameras, resolution, rates, IMU and ground truth");
  cmd->callback([] {});
}

}  // namespace vkvio::app
