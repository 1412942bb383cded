#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# VkVIO and upstream Basalt side by side on one sequence, one after the other, with one config:
# `vkvio bench` (each frontend asked for), then Basalt's basalt_vio (backend time per frame, whole-run
# FPS, trajectory) and basalt_frontend_timing (its frontend time per frame). ATE and RTE of BOTH
# systems come from our own `vkvio eval` against the sequence's ground truth (same association,
# SE(3) alignment and RTE delta for both). Prints one table: FE, BE, E2E, FPS, ATE, RTE and the
# ratios; with nvidia-smi present, also the GPU's SM clock sampled (read-only) during each run.
#
# Usage: bench/compare_basalt.sh SEQ [options]
#   SEQ                  an EuRoC/ASL sequence with mav0/state_groundtruth_estimate0 and calib.json
#                        (what `vkvio simulate` writes)
#   --basalt DIR         the prebuilt Basalt bundle (run.sh, bin/); default $VKVIO_SHARED_DIR/tools/basalt
#                        ($VKVIO_SHARED_DIR: ../shared beside the repository)
#   --vkvio BIN          the vkvio binary; default build/apps/vkvio
#   --calib FILE         default SEQ/calib.json
#   --config FILE        one config for both; default data/config/upstream/basalt_euroc_config.json
#                        (Basalt's own EuRoC config)
#   --frontends LIST     vkvio frontends, comma-separated; default cpu
#   --lite               also the lite preset (vkvio bench --lite)
#   --modes LIST         vkvio playback modes, comma-separated: sync (E2E = FE + BE per frame),
#                        threaded (frontend and backend on their own threads) and/or waited (threaded,
#                        each frame's frontend waiting for the previous frame's backend:
#                        --prediction-wait), kwsync / kwthreaded (sync / threaded with
#                        --gpu-keep-warm: the GPU kept at its clock between frames, Vulkan only);
#                        default sync. Basalt runs once whatever the modes
#   --threaded           the same as --modes threaded
#   --runs LIST          exactly these vkvio runs instead of every mode x frontend, MODE:FRONTEND
#                        comma-separated, e.g. sync:cpu,threaded:vulkan
#   --threads N          Basalt's --num-threads; default all cores (nproc)
#   --out DIR            default out/compare_basalt/<SEQ name>
#   --no-gpu-clock       do not sample nvidia-smi even where it exists
#   --skip-basalt-fe     leave out basalt_frontend_timing (its FE and E2E are then "-")
# Environment: COMPARE_RUN_TIMEOUT_S bounds each vkvio bench run (seconds; default 0 = none), so that
# one stalled run cannot take a device call's whole time; its column is then missing and the exit 1.
# Writes to OUT: table.txt (what is printed), compare.json, vkvio_<mode>_<frontend>/ (vkvio bench output),
# frontend_steps.txt (what each Vulkan run's FE is made of, printed after the table), basalt/
# (trajectory.txt, vio.log, fe.log), clock_<run>.csv (nvidia-smi samples), eval_*.json.
# Exit status: 0 when every run worked, 1 when a run failed (the table still has the others), 2 on
# bad arguments or missing inputs.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

usage() { sed -n '/^# Usage:/,/^# Exit status/p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
die() { echo "compare_basalt.sh: error: $*" >&2; exit 2; }

seq_dir=""
basalt="${VKVIO_BASALT_DIR:-${VKVIO_SHARED_DIR:-$root/../shared}/tools/basalt}"
vkvio="${VKVIO_APP:-$root/build/apps/vkvio}"
calib=""
config="$root/data/config/upstream/basalt_euroc_config.json"
frontends="cpu"
lite=0
modes="sync"
runs_list=""
threads=$(nproc)
out=""
gpu_clock=1
basalt_fe=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --basalt) basalt="${2:?}"; shift 2 ;;
    --vkvio) vkvio="${2:?}"; shift 2 ;;
    --calib) calib="${2:?}"; shift 2 ;;
    --config) config="${2:?}"; shift 2 ;;
    --frontends) frontends="${2:?}"; shift 2 ;;
    --lite) lite=1; shift ;;
    --modes) modes="${2:?}"; shift 2 ;;
    --threaded) modes="threaded"; shift ;;
    --runs) runs_list="${2:?}"; shift 2 ;;
    --threads) threads="${2:?}"; shift 2 ;;
    --out) out="${2:?}"; shift 2 ;;
    --no-gpu-clock) gpu_clock=0; shift ;;
    --skip-basalt-fe) basalt_fe=0; shift ;;
    -h|--help) usage ;;
    -*) die "unknown option $1 (--help lists them)" ;;
    *) [[ -z "$seq_dir" ]] || die "one sequence only (got $seq_dir and $1)"; seq_dir="$1"; shift ;;
  esac
done
[[ -n "$seq_dir" ]] || usage
# The runs (MODE:FRONTEND pairs), checked before anything else.
IFS=',' read -r -a fe_list <<<"$frontends"
IFS=',' read -r -a mode_list <<<"$modes"
pairs=()
if [[ -n "$runs_list" ]]; then
  IFS=',' read -r -a pairs <<<"$runs_list"
  mode_list=()
  for pair in "${pairs[@]}"; do
    [[ "$pair" == *:* ]] || die "--runs: '$pair' is not MODE:FRONTEND"
    [[ " ${mode_list[*]} " == *" ${pair%%:*} "* ]] || mode_list+=("${pair%%:*}")
  done
else
  for mode in "${mode_list[@]}"; do
    for fe in "${fe_list[@]}"; do pairs+=("$mode:$fe"); done
  done
fi
modes=$(IFS=','; echo "${mode_list[*]}")
for mode in "${mode_list[@]}"; do
  [[ "$mode" == sync || "$mode" == threaded || "$mode" == waited || "$mode" == kwsync || "$mode" == kwthreaded ]] ||
    die "--modes: '$mode' is not sync, threaded, waited, kwsync or kwthreaded"
done
[[ -d "$seq_dir/mav0" ]] || die "$seq_dir: no mav0/ folder (not an EuRoC/ASL sequence)"
seq_dir=$(cd "$seq_dir" && pwd)
gt="$seq_dir/mav0/state_groundtruth_estimate0/data.csv"
[[ -f "$gt" ]] || die "$gt: missing (ATE and RTE need the ground truth)"
calib="${calib:-$seq_dir/calib.json}"
[[ -f "$calib" ]] || die "--calib $calib: no such file"
[[ -f "$config" ]] || die "--config $config: no such file"
[[ -x "$vkvio" ]] || die "--vkvio $vkvio: not an executable (build it: cmake --build build --target vkvio)"
[[ -x "$basalt/run.sh" && -x "$basalt/bin/basalt_vio" ]] || die "--basalt $basalt: no run.sh and bin/basalt_vio there"
[[ "$threads" =~ ^[1-9][0-9]*$ ]] || die "--threads $threads: not a positive integer"
calib=$(cd "$(dirname "$calib")" && pwd)/$(basename "$calib")
config=$(cd "$(dirname "$config")" && pwd)/$(basename "$config")
name=$(basename "$seq_dir")
out="${out:-$root/out/compare_basalt/$name}"
mkdir -p "$out" || die "--out $out: cannot create it"
out=$(cd "$out" && pwd)
rm -f "$out/table.txt" "$out/compare.json"
command -v python3 >/dev/null || die "python3 is needed to read the JSON outputs"
have_smi=0
[[ $gpu_clock == 1 ]] && command -v nvidia-smi >/dev/null && nvidia-smi -L >/dev/null 2>&1 && have_smi=1

# Samples the SM clock, utilisation and power every 100 ms into clock_<run>.csv while a run lasts
# (queries only: the clocks are never changed).
sampler_pid=""
start_clock() {
  sampler_pid=""
  [[ $have_smi == 1 ]] || return 0
  nvidia-smi --query-gpu=timestamp,clocks.sm,utilization.gpu,power.draw --format=csv,noheader,nounits -lms 100 \
    >"$out/clock_$1.csv" 2>/dev/null &
  sampler_pid=$!
}
stop_clock() {
  [[ -n "$sampler_pid" ]] || return 0
  kill "$sampler_pid" 2>/dev/null
  wait "$sampler_pid" 2>/dev/null
  sampler_pid=""
}
trap stop_clock EXIT

failed=0
# 1. vkvio bench, one process per mode and frontend (so that each run has its own clock record).
rm -rf "$out"/vkvio_*/ "$out"/eval_*.json "$out"/clock_*.csv
for pair in "${pairs[@]}"; do
  mode=${pair%%:*} fe=${pair#*:}
  {
    tag="${mode}_$fe"
    # --frontend-steps: the log gets what the run's FE is made of (Vulkan host steps; printed below).
    args=("$seq_dir" --calib "$calib" --config "$config" --frontends "$fe" --out "$out/vkvio_$tag" --frontend-steps)
    [[ $lite == 1 ]] && args+=(--lite)
    [[ $mode == threaded ]] && args+=(--threaded)
    [[ $mode == waited ]] && args+=(--threaded --prediction-wait)
    [[ $mode == kw* ]] && args+=(--gpu-keep-warm)
    [[ $mode == kwthreaded ]] && args+=(--threaded)
    echo "compare_basalt: vkvio bench $name --frontends $fe ($mode) ..." >&2
    start_clock "vkvio_$tag"
    timeout "${COMPARE_RUN_TIMEOUT_S:-0}" "$vkvio" bench "${args[@]}" >"$out/vkvio_$tag.log" 2>&1 || { echo "compare_basalt: vkvio bench ($fe, $mode) failed: $(tail -2 "$out/vkvio_$tag.log")" >&2; failed=1; }
    stop_clock
    for run in "$out/vkvio_$tag"/*/; do
      [[ -f "$run/trajectory.csv" ]] || continue
      "$vkvio" eval "$run" "$gt" --json >"$out/eval_vkvio_${mode}_$(basename "$run").json" 2>"$out/eval.err" ||
        echo "compare_basalt: vkvio eval of $run failed: $(tail -1 "$out/eval.err")" >&2
    done
  }
done

# 2. Basalt's VIO (its stdout tables hold the backend time), in its own folder: it writes into the
# working directory.
mkdir -p "$out/basalt"
rm -f "$out/basalt/trajectory.txt"
echo "compare_basalt: basalt_vio $name --num-threads $threads ..." >&2
start_clock basalt_vio
(cd "$out/basalt" && "$basalt/run.sh" basalt_vio --dataset-path "$seq_dir" --cam-calib "$calib" --dataset-type euroc \
  --config-path "$config" --show-gui 0 --save-trajectory tum --save-groundtruth 0 --num-threads "$threads" \
  --use-imu 1 >vio.log 2>&1) || { echo "compare_basalt: basalt_vio failed: $(tail -2 "$out/basalt/vio.log")" >&2; failed=1; }
stop_clock
if [[ -f "$out/basalt/trajectory.txt" ]]; then
  "$vkvio" eval "$out/basalt/trajectory.txt" "$gt" --est-format tum --json >"$out/eval_basalt.json" 2>"$out/eval.err" ||
    { echo "compare_basalt: vkvio eval of Basalt's trajectory failed: $(tail -1 "$out/eval.err")" >&2; failed=1; }
fi
# 3. Basalt's frontend alone (every frame preloaded, one at a time).
if [[ $basalt_fe == 1 ]]; then
  echo "compare_basalt: basalt_frontend_timing $name --num-threads $threads ..." >&2
  start_clock basalt_fe
  "$basalt/run.sh" basalt_frontend_timing --dataset-path "$seq_dir" --cam-calib "$calib" --config-path "$config" \
    --dataset-type euroc --num-threads "$threads" >"$out/basalt/fe.log" 2>&1 ||
    { echo "compare_basalt: basalt_frontend_timing failed: $(tail -2 "$out/basalt/fe.log")" >&2; failed=1; }
  stop_clock
fi
rm -f "$out/eval.err"

python3 - "$out" "$name" "$threads" "$modes" "$config" <<'PY' || failed=1
import glob, json, math, os, re, statistics, sys
out, name, threads, modes, config = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4].split(","), sys.argv[5]

def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None

def clock(run):
    """Median SM clock [MHz], median utilisation [%] and mean power [W] of a run's samples."""
    rows = []
    try:
        with open(os.path.join(out, f"clock_{run}.csv")) as f:
            for line in f:
                parts = [p.strip() for p in line.split(",")]
                if len(parts) >= 4:
                    try:
                        rows.append((float(parts[1]), float(parts[2]), float(parts[3])))
                    except ValueError:
                        pass
    except OSError:
        return None
    if not rows:
        return None
    return {"sm_mhz_median": statistics.median(r[0] for r in rows), "util_pct_median": statistics.median(r[1] for r in rows),
            "power_w_mean": statistics.fmean(r[2] for r in rows), "samples": len(rows)}

columns = []  # one per system run: label, fe, be, e2e, fps, ate, rte, frames, clock
benches = [(m, b) for m in modes for b in sorted(glob.glob(os.path.join(out, f"vkvio_{m}_*", "bench.json")))]
for mode, bench in benches:
    tag = os.path.basename(os.path.dirname(bench))[len("vkvio_"):]
    for row in (load(bench) or {}).get("rows", []):
        t = row.get("timing_ms", {})
        run = f"{name}_{row['frontend']}" + ("_lite" if row.get("preset") == "lite" else "")
        ev = load(os.path.join(out, f"eval_vkvio_{mode}_{run}.json")) or {}
        columns.append({"label": f"vkvio {row['frontend']}" + (" lite" if row.get("preset") == "lite" else "")
                        + (f" {mode}" if len(modes) > 1 else ""), "mode": mode,
                        "fe_ms": t.get("frontend", {}).get("mean"), "be_ms": t.get("backend", {}).get("mean"),
                        "e2e_ms": t.get("e2e", {}).get("mean"), "e2e_p99_ms": t.get("e2e", {}).get("p99"),
                        "fps": row.get("fps"), "frames": row.get("frames"),
                        # whole-run FPS over the pipeline's bound 1000 / max(FE, BE): 1 = full overlap
                        "overlap": (row["fps"] * max(t["frontend"]["mean"], t["backend"]["mean"]) / 1000.0
                                    if row.get("fps") and t.get("frontend", {}).get("mean") is not None
                                    and t.get("backend", {}).get("mean") is not None else None),
                        "ate_m": ev.get("ate_rmse_m"), "rte_m": ev.get("rte_rmse_m"), "clock": clock(f"vkvio_{tag}")})

basalt = {"label": f"Basalt {threads}t", "fe_ms": None, "be_ms": None, "e2e_ms": None, "e2e_p99_ms": None, "fps": None,
          "overlap": None, "frames": None, "ate_m": None, "rte_m": None, "clock": clock("basalt_vio")}
number = r"([-+0-9.eE]+)"
try:
    vio = open(os.path.join(out, "basalt", "vio.log")).read()
    sums = vio.split("=== stats sums ===", 1)
    m = re.search(r"^measure\s+\(\s*(\d+)\):\s*" + number + r"\+-", sums[1] if len(sums) > 1 else "", re.M)
    if m:
        basalt["frames"], basalt["be_ms"] = int(m.group(1)), float(m.group(2))
    m = re.search(r"Total runtime:\s*" + number + "s", vio)
    if m and basalt["frames"]:
        basalt["fps"] = basalt["frames"] / float(m.group(1))
except OSError:
    pass
try:
    m = re.search(r"ms/frame mean\s+" + number, open(os.path.join(out, "basalt", "fe.log")).read())
    if m:
        basalt["fe_ms"] = float(m.group(1))
        basalt["clock_fe"] = clock("basalt_fe")
except OSError:
    pass
if basalt["fe_ms"] is not None and basalt["be_ms"] is not None:
    basalt["e2e_ms"] = basalt["fe_ms"] + basalt["be_ms"]  # the harness's FE + basalt_vio's backend
ev = load(os.path.join(out, "eval_basalt.json")) or {}
basalt["ate_m"], basalt["rte_m"] = ev.get("ate_rmse_m"), ev.get("rte_rmse_m")

def ok(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)

def ratio(key, col):
    """Times: Basalt / vkvio (> 1: vkvio faster). FPS, ATE, RTE: vkvio / Basalt (ATE < 1: vkvio better)."""
    a, b = col.get(key), basalt.get(key)
    if not (ok(a) and ok(b)) or a == 0 or b == 0:
        return None
    return b / a if key.endswith("_ms") else a / b

metrics = [("FE [ms]", "fe_ms", "{:.3f}"), ("BE [ms]", "be_ms", "{:.3f}"), ("E2E [ms]", "e2e_ms", "{:.3f}"),
           ("E2E p99 [ms]", "e2e_p99_ms", "{:.3f}"), ("FPS", "fps", "{:.1f}"),
           ("FPS x max(FE,BE)/1000", "overlap", "{:.2f}"), ("ATE [m]", "ate_m", "{:.4f}"),
           ("RTE [m]", "rte_m", "{:.4f}")]
fmt_cell = lambda f, v: f.format(v) if ok(v) else "-"
head = ["", basalt["label"]]
for c in columns:
    head += [c["label"], "ratio"]
lines = [head]
for title, key, f in metrics:
    line = [title, fmt_cell(f, basalt[key])]
    for c in columns:
        r = ratio(key, c)
        line += [fmt_cell(f, c[key]), f"{r:.2f}x" if r is not None else "-"]
    lines.append(line)
if any(c["clock"] for c in columns) or basalt["clock"]:
    line = ["SM clock [MHz]", fmt_cell("{:.0f}", (basalt["clock"] or {}).get("sm_mhz_median"))]
    for c in columns:
        line += [fmt_cell("{:.0f}", (c["clock"] or {}).get("sm_mhz_median")), ""]
    lines.append(line)
line = ["frames", fmt_cell("{}", basalt["frames"])]
for c in columns:
    line += [fmt_cell("{}", c["frames"]), ""]
lines.append(line)
widths = [max(len(l[i]) for l in lines) for i in range(len(head))]
mode_words = {"sync": "synchronous (E2E = FE + BE per frame)", "threaded": "threaded (E2E: latency, 2 frames in flight)",
              "waited": "waited (threaded, --prediction-wait)",
              "kwsync": "kwsync (synchronous, --gpu-keep-warm)", "kwthreaded": "kwthreaded (threaded, --gpu-keep-warm)"}
text = [f"compare_basalt {name}: config {os.path.basename(config)}, Basalt --num-threads {threads}, vkvio "
        + ", ".join(mode_words[m] for m in modes)]
text += ["  ".join(cell.rjust(w) if i else cell.ljust(w) for i, (cell, w) in enumerate(zip(l, widths))) for l in lines]
text.append("ratio: FE/BE/E2E = Basalt / vkvio (> 1: vkvio faster); FPS, ATE, RTE = vkvio / Basalt (ATE, RTE < 1: vkvio "
            "more accurate). Basalt: FE from basalt_frontend_timing, BE = basalt_vio 'measure', E2E = FE + BE, FPS = "
            "frames / its Total runtime. ATE/RTE of both by vkvio eval (SE(3), RTE delta 6 frames)")
if not columns or not ok(basalt["ate_m"]) or not all(ok(c["ate_m"]) for c in columns):
    text.append("warning: some runs have no ATE (a run failed: see the logs in " + out + ")")
report = "\n".join(text) + "\n"
print(report, end="")
tmp = os.path.join(out, ".table.txt.tmp")
open(tmp, "w").write(report)
os.replace(tmp, os.path.join(out, "table.txt"))
for c in columns:
    c["ratios"] = {k: ratio(k, c) for _, k, _ in metrics}
tmp = os.path.join(out, ".compare.json.tmp")
json.dump({"sequence": name, "config": config, "basalt_threads": int(threads), "modes": modes, "basalt": basalt,
           "vkvio": columns}, open(tmp, "w"), indent=2)
os.replace(tmp, os.path.join(out, "compare.json"))
sys.exit(0 if columns and ok(basalt["ate_m"]) and all(ok(c["ate_m"]) for c in columns) else 1)
PY
# What each Vulkan run's FE is made of (vkvio bench --frontend-steps; none for the CPU frontend).
for log in "$out"/vkvio_*.log; do
  [[ -f "$log" ]] || continue
  tag=$(basename "$log" .log)
  grep -h "frontend host steps" "$log" | sed "s/^ */${tag#vkvio_}: /"
done | tee "$out/frontend_steps.txt"
exit $failed
