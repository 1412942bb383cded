// SPDX-License-Identifier: BSD-3-Clause
// `vkvio bench --dask SCHEDULER`: the bench's grid as Dask tasks, run by the Python package's
// vkvio.batch (python/vkvio/batch.py), which gathers the same bench.json and table.
#pragma once

#include <string>
#include <vector>

namespace vkvio::app {

/// Replaces this process with `python3 -m vkvio.batch ARGS...` (VKVIO_PYTHON picks the
/// interpreter). The vkvio package beside this program (the build tree's python/, or the
/// installed package this program came in) goes first on PYTHONPATH, and VKVIO_APP names this
/// program so that every cell runs the same build. Returns only by throwing vkvio::Error.
[[noreturn]] void exec_bench_on_dask(const std::vector<std::string>& batch_args);

}  // namespace vkvio::app
