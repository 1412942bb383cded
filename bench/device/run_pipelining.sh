#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 25 item 2 (pipelining, decode-ahead) on the GPU machine in one device call, ~3-4 min:
#   1. decode_bench on the render (the reader alone, 1/2/4 threads and the automatic count);
#   2. vkvio bench with the Vulkan then the CPU frontend: sync, threaded with 1 decode thread (the
#      reader as before this change), threaded (the default: the next frame's frontend beside the
#      backend, automatic decode threads) and waited (threaded with --prediction-wait), the SM
#      clock sampled during each (nvidia-smi, read-only);
#   3. one table: FPS, FE, BE, E2E mean and p99, 1000 / max(FE, BE), FPS over it, ATE, frames
#      with an IMU prediction.
# Uses the render of run_headline.sh when the warm machine still has it (/tmp/vkvio_headline/v101),
# else renders the first PIPE_T_END (60) seconds of V1_01 with 16 threads.
# Here: bench/device/collect_libs.sh --no-validation-layer (carries vkvio and decode_bench).
# There, .device carried:  bench/device/run_pipelining.sh      Knobs: OUT, PIPE_SEQ, PIPE_T_END,
# PIPE_FRONTENDS (vulkan,cpu), PIPE_MODES (sync,threaded_d1,threaded,waited), PIPE_MAX_FRAMES (all),
# T_RUN (seconds a run).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
dev=$root/.device
O=${OUT:-$root/out/pipelining}
mkdir -p "$O"
[[ -x $dev/bin/vkvio && -x $dev/bin/decode_bench ]] || {
  echo "error: $dev/bin/vkvio or decode_bench missing: run bench/device/collect_libs.sh here and carry .device" >&2
  exit 2
}
export LD_LIBRARY_PATH="$dev/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json}
summary=$O/summary.txt
{
  echo "run_pipelining $(date -u +%FT%TZ) on $(hostname), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-) x $(nproc), load $(cut -d' ' -f1-3 /proc/loadavg)"
  (nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv,noheader 2>/dev/null || true)
} >"$summary"

seq=${PIPE_SEQ:-/tmp/vkvio_headline/v101}
if [[ ! -f $seq/mav0/cam0/data.csv ]]; then
  seq=/tmp/vkvio_pipelining/v101
  mkdir -p "$(dirname "$seq")"
  t0=$SECONDS
  "$dev/bin/vkvio" simulate "$seq" --trajectory data/trajectories/V101_body.csv --imu data/trajectories/V101_imu.csv \
    --scene room --seed 1 --threads 16 --t-end "${PIPE_T_END:-60}" --overwrite --quiet >"$O/render.log" 2>&1
  echo "render of ${PIPE_T_END:-60} s rc=$? in $((SECONDS - t0)) s" >>"$summary"
fi

timeout 90 "$dev/bin/decode_bench" "$seq" --threads 1,2,4,0 --max-frames 600 >"$O/decode.txt" 2>&1
echo "decode_bench rc=$?" >>"$summary"
cat "$O/decode.txt" >>"$summary"

IFS=',' read -r -a fes <<<"${PIPE_FRONTENDS:-vulkan,cpu}"
IFS=',' read -r -a modes <<<"${PIPE_MODES:-sync,threaded_d1,threaded,waited}"
for fe in "${fes[@]}"; do
  for mode in "${modes[@]}"; do
    args=("$seq" --calib "$seq/calib.json" --config data/config/upstream/basalt_euroc_config.json --frontends "$fe"
          --out "$O/runs/${mode}_$fe" ${PIPE_MAX_FRAMES:+--max-frames "$PIPE_MAX_FRAMES"})
    case $mode in
      sync) ;;
      threaded_d1) args+=(--threaded --decode-threads 1) ;;
      threaded) args+=(--threaded) ;;
      waited) args+=(--threaded --prediction-wait) ;;
      *) echo "unknown mode $mode" >>"$summary"; continue ;;
    esac
    mkdir -p "$O/runs"
    sampler=""
    if command -v nvidia-smi >/dev/null; then
      nvidia-smi --query-gpu=timestamp,clocks.sm,utilization.gpu,power.draw --format=csv,noheader,nounits -lms 100 \
        >"$O/runs/clock_${mode}_$fe.csv" 2>/dev/null &
      sampler=$!
    fi
    timeout "${T_RUN:-120}" "$dev/bin/vkvio" bench "${args[@]}" >"$O/runs/${mode}_$fe.log" 2>&1
    echo "vkvio bench $fe $mode rc=$?" >>"$summary"
    [[ -n "$sampler" ]] && { kill "$sampler" 2>/dev/null; wait "$sampler" 2>/dev/null; }
  done
done

python3 - "$O/runs" >"$O/table.txt" <<'PY'
import csv, glob, json, os, statistics, sys
runs = sys.argv[1]
print(f"{'run':<22}{'FPS':>8}{'FE':>8}{'BE':>8}{'E2E':>8}{'p99':>8}{'bound':>8}{'FPS/bd':>8}{'ATE m':>9}{'pred':>7}{'SM MHz':>8}")
for bench in sorted(glob.glob(os.path.join(runs, "*", "bench.json"))):
    tag = os.path.basename(os.path.dirname(bench))
    for row in json.load(open(bench)).get("rows", []):
        t = row.get("timing_ms", {})
        fe, be = t.get("frontend", {}).get("mean"), t.get("backend", {}).get("mean")
        e2e = t.get("e2e", {})
        bound = 1000.0 / max(fe, be) if fe and be else float("nan")
        extra = row.get("extra", {})
        pred = f"{extra.get('frames_with_prediction', '-')}/{extra.get('frames_pushed', '-')}"
        clock = "-"
        try:
            c = [float(r[1]) for r in csv.reader(open(os.path.join(runs, f"clock_{tag}.csv"))) if len(r) > 3]
            clock = f"{statistics.median(c):.0f}" if c else "-"
        except (OSError, ValueError):
            pass
        fps = row.get("fps") or float("nan")
        print(f"{tag:<22}{fps:>8.1f}{fe:>8.3f}{be:>8.3f}{e2e.get('mean', float('nan')):>8.3f}{e2e.get('p99', float('nan')):>8.3f}"
              f"{bound:>8.1f}{fps / bound:>8.2f}{row.get('ate_rmse_m') or float('nan'):>9.4f}{pred:>7}{clock:>8}")
PY
cat "$summary" "$O/table.txt"
(cd "$O" && tar czf all.tar.gz runs $(ls render.log 2>/dev/null) && rm -rf runs render.log)
ls -la "$O"
