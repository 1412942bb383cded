#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Issues 19 and 25 in one short device call (about 5 min on a 16-core host), for when little device
# time is left: the first COMPACT_T_END seconds of V1_01 rendered there, then
#   1. bench/compare_basalt.sh: vkvio with the Vulkan frontend threaded (the headline), synchronous,
#      and threaded with the lite preset, against upstream Basalt (16 threads) on the same frames,
#      with the SM clock sampled during each run;
#   2. bench/device/run_backend_replay.sh --record: the backend alone at 1, 4 and 16 threads.
# Each step has its own time limit, so what finished comes back even if a later step is cut.
# Here: the same .device as run_all.sh (collect_libs.sh, run_headline.sh --collect,
# run_backend_replay.sh --collect - - BASE). There: OUT=$OUT bench/device/run_compact.sh
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
source "$root/bench/device/lib.sh"
cd "$root"
dev=$root/.device
O=${OUT:-$root/out/compact}
mkdir -p "$O"
export LD_LIBRARY_PATH="$dev/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json}
work=/tmp/vkvio_headline
seq=$work/v101
mkdir -p "$work"
summary=$O/summary.txt
machine_header run_compact >"$summary"
tar -xzf "$dev/basalt.tgz" -C "$work" || { echo "error: cannot unpack $dev/basalt.tgz" >&2; exit 2; }
t0=$SECONDS
timeout "${T_RENDER:-90}" "$dev/bin/vkvio" simulate "$seq" --trajectory data/trajectories/V101_body.csv \
  --imu data/trajectories/V101_imu.csv --scene room --seed 1 --threads "$(nproc)" --overwrite --quiet \
  --t-end "${COMPACT_T_END:-60}" >"$O/render.log" 2>&1
echo "render rc=$? in $((SECONDS - t0)) s: $(tail -1 "$O/render.log")" >>"$summary"

t1=$SECONDS
timeout "${T_COMPARE:-150}" bench/compare_basalt.sh "$seq" --vkvio "$dev/bin/vkvio" --basalt "$work/basalt" \
  --runs "${COMPACT_RUNS:-threaded:vulkan,sync:vulkan}" --lite --threads 16 --out "$O/compare" \
  >"$O/compare.txt" 2>"$O/compare.log"
echo "compare_basalt rc=$? in $((SECONDS - t1)) s" >>"$summary"
cat "$O/compare.txt" >>"$summary"

OUT=$O/backend BACKEND_THREADS=${BACKEND_THREADS:-1,4,16} T_RECORD=${T_RECORD:-60} T_REPLAY=${T_REPLAY:-90} \
  timeout "${T_BACKEND:-170}" bench/device/run_backend_replay.sh --record "$seq"
echo "backend rc=$?" >>"$summary"
cat "$O/backend/summary.txt" >>"$summary" 2>/dev/null
(cd "$O" && tar czf all.tar.gz compare compare.log render.log backend 2>/dev/null && rm -rf compare backend)
cat "$summary"
