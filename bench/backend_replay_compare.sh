#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Two or more builds of backend_replay on one recording, interleaved (build A, build B, ... for 1
# thread, then for 2, ROUNDS times), so that a shared machine's load hits them alike; prints the
# median over the rounds of each build's wall mean / median / p99 and CPU time per frame.
# Usage: bench/backend_replay_compare.sh REC CALIB CONFIG ROUNDS OUT_DIR BIN...
set -euo pipefail
rec=$1 calib=$2 config=$3 rounds=$4 out=$5
shift 5
mkdir -p "$out"
for r in $(seq 1 "$rounds"); do
  for t in ${COMPARE_THREADS:-1 2}; do
    n=0
    for bin in "$@"; do
      n=$((n + 1))
      "$bin" --replay "$rec" --calib "$calib" --config "$config" --threads "$t" --repeats 1 \
        --json "$out/b$n.t$t.r$r.json" >"$out/b$n.t$t.r$r.txt" 2>&1
    done
  done
done
python3 - "$out" "$rounds" "$#" ${COMPARE_THREADS:-1 2} <<'PY'
import json, statistics, sys
out, rounds, nbins, threads = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
for t in threads:
    for b in range(1, nbins + 1):
        runs = [json.load(open(f"{out}/b{b}.t{t}.r{r}.json"))["runs"][0] for r in range(1, rounds + 1)]
        med = lambda f: statistics.median(f(x) for x in runs)
        print(f"build {b} threads {t}: wall mean {med(lambda x: x['add_frame_ms']['mean']):.3f} median "
              f"{med(lambda x: x['add_frame_ms']['median']):.3f} p99 {med(lambda x: x['add_frame_ms']['p99']):.3f} ms, "
              f"CPU {med(lambda x: x['cpu_ms_mean']):.3f} ms/frame, hash {runs[0]['trajectory_hash']}")
PY
