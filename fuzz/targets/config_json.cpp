// SPDX-License-Identifier: BSD-3-Clause
// Basalt's config JSON ("value0": "config.optical_flow_*" and "config.vio_*"), read by both the
// frontend and the backend loaders as `vkvio run --config` does.
#include <string>
#include <vector>

#include "../fuzz_target.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/frontend/frontend_config.hpp"

VKVIO_FUZZ_TARGET(config_json) {
  namespace fz = vkvio::fuzz;
  const auto path = fz::scratch_dir("config_json") / "config.json";
  fz::write_bytes(path, data);
  std::vector<std::string> warnings;  // collected, not printed: the fuzzer's output stays readable
  fz::expect_clean_errors([&] { (void)vkvio::frontend::load_frontend_config(path, &warnings); });
  fz::expect_clean_errors([&] { (void)vkvio::backend::load_backend_config(path, &warnings); });
}
