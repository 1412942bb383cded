#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 20's accuracy table in one device call (a 16-core host): the six shared EuRoC ground-truth
# trajectories (MH01, MH03, MH04 in the hall, V101, V201, V202 in the room; synthesised IMU, seed 1)
# rendered there by `vkvio simulate`, all six at once; then bench/compare_basalt.sh on each (the six
# in parallel too: accuracy only, the timings of this call mean nothing): vkvio with the CPU
# frontend synchronous and with the Vulkan frontend threaded, and upstream Basalt with 16 threads,
# Basalt's EuRoC config for both; ATE and RTE of all by `vkvio eval`. Prints the table of ATE/RTE
# and the ratios (vkvio / Basalt) with their means.
#
# Here, where the build and ../shared are:
#   bench/device/collect_libs.sh --no-validation-layer   # .device/bin, .device/lib
#   bench/device/run_accuracy.sh --collect               # .device/accuracy/gt (6 GTs, ~1.7 MB),
#                                                        # .device/basalt.tgz (~10 MB)
# On the lent machine, .device carried:
#   bench/device/run_accuracy.sh
# The same .device serves run_headline.sh (45 MB with both collected). On 16 cores (H200 host,
# 2026-12-22) renders took 157 s (MH01's 3640 frames the longest) and two vkvio runs + Basalt per
# sequence 124 s; the default four runs (both frontends x both threading modes, what issue 20's
# "done when" asks for; estimated ~200 s, T_RUNS bounds them) make ~6-7 min; should it not fit in one
# call, ACC_SEQS="MH01 MH03 MH04" and ACC_SEQS="V101 V201 V202" split it in two.
# Knobs: OUT (default out/accuracy), ACC_SEQS (names, default all six), ACC_RUNS (compare_basalt
# --runs, default sync:cpu,threaded:cpu,sync:vulkan,threaded:vulkan; sync:cpu,threaded:vulkan for
# the shorter table of 2026-12-22), ACC_T_END (render only the first S seconds of each),
# ACC_THREADS (Basalt's threads, 16), T_RENDER, T_RUNS (seconds each phase may take; 240, 330),
# VK_DRIVER_FILES (default: the NVIDIA ICD). Writes $OUT/table.txt, $OUT/accuracy.json and
# $OUT/all.tar.gz (each sequence's compare folder and logs).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
source "$root/bench/device/lib.sh"
dev=$root/.device
seqs=(${ACC_SEQS:-MH01 MH03 MH04 V101 V201 V202})

if [[ "${1:-}" == "--collect" ]]; then
  set -e
  shared="${VKVIO_SHARED_DIR:-$root/../shared}"
  rm -rf "$dev/accuracy"
  mkdir -p "$dev/accuracy/gt"
  for s in "${seqs[@]}"; do cp "$shared/data/euroc_gt_body/${s}_body.csv" "$dev/accuracy/gt/"; done
  if [[ ! -f "$dev/basalt.tgz" ]]; then
    tar -czf "$dev/basalt.tgz.tmp" -C "$shared/tools" basalt && mv "$dev/basalt.tgz.tmp" "$dev/basalt.tgz"
  fi
  du -sh "$dev"/* "$dev"
  exit 0
fi

O=${OUT:-$root/out/accuracy}
mkdir -p "$O"
for need in "$dev/bin/vkvio" "$dev/basalt.tgz" "$dev/accuracy/gt"; do
  [[ -e "$need" ]] || { echo "error: $need is missing: run collect_libs.sh and run_accuracy.sh --collect here, and carry .device" >&2; exit 2; }
done
export LD_LIBRARY_PATH="$dev/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json}
work=/tmp/vkvio_accuracy
mkdir -p "$work"
tar -xzf "$dev/basalt.tgz" -C "$work" || { echo "error: cannot unpack $dev/basalt.tgz" >&2; exit 2; }
cores=$(nproc)
per_render=$(((cores + ${#seqs[@]} - 1) / ${#seqs[@]}))
summary=$O/summary.txt
machine_header run_accuracy >"$summary"

# A trajectory whose cameras pass closer to an object than the scene check allows is rendered
# again with a smaller clearance (the check refuses before rendering; MH04 needs 0.2 m for pillar
# c1; MH03 renders at 0.25 m since data/scenes/hall.json moved pillar b2 off its path).
render() {
  local s=$1 scene=room
  [[ $s == MH* ]] && scene=hall
  for clearance in 0.25 0.2 0.1; do
    if "$dev/bin/vkvio" simulate "$work/$s" --trajectory "$dev/accuracy/gt/${s}_body.csv" --scene "$scene" --seed 1 \
      --clearance "$clearance" --room-margin "$clearance" --threads "$per_render" --overwrite --quiet \
      ${ACC_T_END:+--t-end "$ACC_T_END"} >"$O/render_$s.log" 2>&1; then
      return 0
    fi
    grep -q "needs at least" "$O/render_$s.log" || return 1
  done
  return 1
}
t0=$SECONDS
pids=()
for s in "${seqs[@]}"; do render "$s" & pids+=($!); done
# The whole phase is bounded: a render still going after T_RENDER is stopped (by its own pid).
( sleep "${T_RENDER:-240}"; for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done ) &
watchdog=$!
for i in "${!seqs[@]}"; do
  wait "${pids[$i]}"; echo "render ${seqs[$i]} rc=$? ($(tail -1 "$O/render_${seqs[$i]}.log"))" >>"$summary"
done
kill "$watchdog" 2>/dev/null
echo "renders done in $((SECONDS - t0)) s" >>"$summary"

t1=$SECONDS
pids=()
for s in "${seqs[@]}"; do
  [[ -f "$work/$s/mav0/cam0/data.csv" ]] || continue
  timeout "${T_RUNS:-330}" bench/compare_basalt.sh "$work/$s" --vkvio "$dev/bin/vkvio" --basalt "$work/basalt" \
    --runs "${ACC_RUNS:-sync:cpu,threaded:cpu,sync:vulkan,threaded:vulkan}" --threads "${ACC_THREADS:-16}" --skip-basalt-fe --no-gpu-clock \
    --out "$O/compare/$s" >"$O/compare_$s.txt" 2>"$O/compare_$s.log" &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
echo "runs done in $((SECONDS - t1)) s" >>"$summary"

python3 - "$O" "${seqs[@]}" <<'PY'
import json, os, statistics, sys
out, seqs = sys.argv[1], sys.argv[2:]
rows, ratios = [], {}
for s in seqs:
    try:
        c = json.load(open(os.path.join(out, "compare", s, "compare.json")))
    except (OSError, ValueError):
        rows.append([s, "failed"])
        continue
    b = c["basalt"]
    row = [s, f"{b['ate_m']:.4f}" if b.get("ate_m") else "-", f"{b['rte_m']:.4f}" if b.get("rte_m") else "-"]
    for v in c["vkvio"]:
        ra, rr = v["ratios"].get("ate_m"), v["ratios"].get("rte_m")
        row += [f"{v['ate_m']:.4f}" if v.get("ate_m") else "-", f"{ra:.2f}x" if ra else "-", f"{rr:.2f}x" if rr else "-"]
        if ra:
            ratios.setdefault(v["label"], {"ate": [], "rte": []})["ate"].append(ra)
        if rr:
            ratios[v["label"]]["rte"].append(rr)
    rows.append(row)
labels = list(ratios)
head = ["sequence", "Basalt ATE", "Basalt RTE"]
for l in labels:
    head += [f"{l} ATE", "ATE ratio", "RTE ratio"]
lines = [head] + rows
mean = ["mean ratio", "", ""]
for l in labels:
    a, r = ratios[l]["ate"], ratios[l]["rte"]
    mean += ["", f"{statistics.fmean(a):.3f}x" if a else "-", f"{statistics.fmean(r):.3f}x" if r else "-"]
lines.append(mean)
w = [max(len(l[i]) if i < len(l) else 0 for l in lines) for i in range(len(head))]
text = "\n".join("  ".join(c.rjust(w[i]) if i else c.ljust(w[i]) for i, c in enumerate(l)) for l in lines)
text += "\nratio = vkvio / Basalt (< 1: vkvio more accurate); ATE SE(3)-aligned RMSE, RTE delta 6 frames, both by vkvio eval\n"
print(text, end="")
open(os.path.join(out, "table.txt"), "w").write(text)
json.dump({"ratios": ratios, "rows": rows}, open(os.path.join(out, "accuracy.json"), "w"), indent=2)
PY
cat "$summary"
(cd "$O" && tar czf all.tar.gz compare compare_*.txt compare_*.log render_*.log 2>/dev/null &&
  rm -rf compare compare_*.txt compare_*.log render_*.log)
ls -la "$O"
