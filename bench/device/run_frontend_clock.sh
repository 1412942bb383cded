#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 25 item 1 in one device call: the Vulkan frontend at the clock the GPU really runs at.
# frontend_vulkan_bench back to back and paced (an idle gap of 5 ms, and of 50 ms = 20 Hz, between
# frames), each without and with --gpu-keep-warm (default, and 16x heavier), on EuRoC (2x752x480), 2x1440x1080 and 4x the
# pixels of each (2x1504x960, 2x2880x2160), while nvidia-smi samples the SM clock, utilisation and
# power every 100 ms (read-only; skipped where nvidia-smi is absent, e.g. on lavapipe). The program
# never changes clocks. Writes $OUT/summary.txt (one table) and $OUT/clock_runs.tar.gz (every bench
# JSON and log, every nvidia-smi sample).
# Here, once:  cmake --build build --target frontend_vulkan_bench
#              bench/device/run_frontend_clock.sh --collect [build-dir]   # -> .device_fe/ (~10 MB)
# There (carry .device_fe), from the repository root:  bench/device/run_frontend_clock.sh
# Knobs: OUT (default out/frontend_clock), FE_FRAMES (back-to-back frames, 400; FE_BIG_FRAMES for
# 2x2880x2160, 150), FE_WARMUP (back-to-back frames not measured, 30), FE_PACED5_FRAMES
# (150), FE_PACED50_FRAMES (60), FE_CASES (space-separated bench case names), FE_PACES ("0 5 50"),
# FE_KEEP_WARM ("off on heavy"), FE_PYRAMIDS ("levels"; "levels fused level1-fused" A/Bs the
# one-dispatch pyramid and the level-1-then-fused one in the same call; MODE@WxH also sets the
# fused tile, e.g. fused@8x8), FE_MODES_ARGS (extra bench arguments, e.g. --no-in-place, or
# --as-pipeline: a row with process() called as the odometry calls it),
# VK_DRIVER_FILES (default: the NVIDIA ICD when present).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
source "$root/bench/device/lib.sh"
dev="$root/.device_fe"

if [[ "${1:-}" == "--collect" ]]; then
  set -e
  build=$(cd "${2:-$root/build}" && pwd)
  bench="$build/bench/frontend_vulkan_bench"
  [[ -x "$bench" ]] || { echo "error: $bench is missing: cmake --build $build --target frontend_vulkan_bench" >&2; exit 1; }
  rm -rf "$dev"
  mkdir -p "$dev/bin" "$dev/lib"
  cp "$bench" "$dev/bin/"
  copy_dependencies "$dev/bin/frontend_vulkan_bench" "$dev/lib"
  # The benchmark's EuRoC case reads data/euroc_v101_first95 under its shared folder: the 12 real
  # V1_01 frames the repository ships (it plays them forth and back); the synthetic cases tile
  # data/textures (up to 6 real photos from ../shared when there; else the EuRoC frames alone).
  d="$dev/shared/data"
  for cam in cam0 cam1; do
    mkdir -p "$d/euroc_v101_first95/mav0/$cam/data"
    cp "$root/data/euroc_v101_frames/mav0/$cam/data/"*.png "$d/euroc_v101_first95/mav0/$cam/data/"
  done
  shared="${VKVIO_SHARED_DIR:-$root/../shared}"
  mkdir -p "$d/textures"
  if [[ -d "$shared/data/textures" ]]; then
    files=("$shared/data/textures"/*.png)
    for ((i = 0; i < 6 && i < ${#files[@]}; ++i)); do cp "${files[$i]}" "$d/textures/"; done
  fi
  echo "collected into $dev:"
  du -sh "$dev"/* "$dev"
  exit 0
fi

[[ -x "$dev/bin/frontend_vulkan_bench" ]] || { echo "error: $dev/bin/frontend_vulkan_bench is missing: run $0 --collect here and carry .device_fe" >&2; exit 2; }
OUT="${OUT:-$root/out/frontend_clock}"
runs="$OUT/runs"
mkdir -p "$runs"
export LD_LIBRARY_PATH="$dev/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
nvidia_icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
[[ -z "${VK_DRIVER_FILES:-}" && -f "$nvidia_icd" ]] && export VK_DRIVER_FILES="$nvidia_icd"
smi=$(command -v nvidia-smi || true)
summary="$OUT/summary.txt"
{
  echo "run_frontend_clock $(date -u +%FT%TZ) on $(hostname), commit $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-) x $(nproc)"
  if [[ -n "$smi" ]]; then
    "$smi" --query-gpu=name,driver_version,clocks.max.sm,clocks.applications.graphics,power.limit --format=csv 2>&1
  else
    echo "nvidia-smi absent: no clock, utilisation or power samples"
  fi
} >"$summary"

cases=${FE_CASES:-"euroc_2x752x480 synthetic_2x1504x960 synthetic_2x1440x1080 synthetic_2x2880x2160"}
paces=${FE_PACES:-"0 5 50"}
keep_warm=${FE_KEEP_WARM:-"off on heavy"}
pyramids=${FE_PYRAMIDS:-"levels"}
for kw in $keep_warm; do
  for pace in $paces; do
    for c in $cases; do
      # the pyramid variants back to back, so that all see the same clock
      for pyr in $pyramids; do
        name="${c}_pace${pace}_kw${kw}_pyr${pyr/@/_}"
        n_b2b=${FE_FRAMES:-400}
        # 2x2880x2160 holds 25 MB per frame in memory: fewer frames.
        [[ "$c" == synthetic_2x2880x2160 ]] && n_b2b=${FE_BIG_FRAMES:-150}
        case "$pace" in
          0) frames="--frames $n_b2b --warmup ${FE_WARMUP:-30}" ;;
          5) frames="--paced-frames ${FE_PACED5_FRAMES:-150}" ;;
          *) frames="--paced-frames ${FE_PACED50_FRAMES:-60}" ;;
        esac
        args=(--skip-cpu --only "$c" --pace-ms "$pace" --pyramid "${pyr%%@*}" --json "$runs/$name.json")
        [[ "$pyr" == *@* ]] && args+=(--fused-tile "${pyr#*@}")
        # on: the default keep-warm (64 x 64 invocations x 2048 steps every 2 ms idle, a few µs);
        # heavy: 16x longer dispatches, in case the default is too light to hold the clock.
        [[ "$kw" == on ]] && args+=(--gpu-keep-warm)
        [[ "$kw" == heavy ]] && args+=(--gpu-keep-warm --keep-warm-iterations 32768)
        sampler=""
        if [[ -n "$smi" ]]; then
          "$smi" --query-gpu=timestamp,clocks.sm,utilization.gpu,power.draw --format=csv,noheader,nounits -lms 100 \
            >"$runs/$name.smi.csv" 2>/dev/null &
          sampler=$!
          sleep 0.3  # the first samples show the clock before the run
        fi
        # shellcheck disable=SC2086  # $frames and FE_MODES_ARGS are word lists
        VKVIO_SHARED_DIR="$dev/shared" timeout 240 "$dev/bin/frontend_vulkan_bench" "${args[@]}" $frames ${FE_MODES_ARGS:-} \
          >"$runs/$name.txt" 2>&1
        rc=$?
        [[ -n "$sampler" ]] && { kill "$sampler" 2>/dev/null; wait "$sampler" 2>/dev/null; }
        echo "$name rc=$rc"
      done
    done
  done
done

# One table: per case, pace, keep-warm and input mode, the wall and GPU times, the first frame,
# the dispatches and barriers per frame, the clock/utilisation/power sampled during that run, and
# two host steps: the image write (images) and the wall time less the fence wait (host_own).
python3 - "$runs" >>"$summary" <<'PY'
import csv, glob, json, os, statistics, sys
runs = sys.argv[1]
def smi_stats(path):
    clocks, utils, powers = [], [], []
    if os.path.exists(path):
        for row in csv.reader(open(path)):
            try:
                clocks.append(float(row[1])); utils.append(float(row[2])); powers.append(float(row[3]))
            except (ValueError, IndexError):
                pass
    if not clocks:
        return "-", "-", "-"
    return f"{statistics.median(clocks):.0f}", f"{statistics.mean(utils):.0f}", f"{statistics.mean(powers):.0f}"
head = ("case", "pace", "kw", "pyr", "mode", "wall_mean", "wall_p50", "wall_p99", "gpu_mean", "pyr", "track", "det", "match",
        "first_wall", "first/p50", "disp", "barr", "warm_disp", "sm_MHz_p50", "util%", "power_W", "images", "host_own")
def line(values):
    widths = {0: "<22", 1: ">5", 2: ">4", 3: ">18", 4: ">14"}
    return " ".join(f"{v:{widths.get(i, '>10')}}" for i, v in enumerate(values))
print(line(head))
rows = []
for path in sorted(glob.glob(os.path.join(runs, "*.json"))):
    name = os.path.basename(path)[:-5]
    try:
        data = json.load(open(path))
    except (OSError, ValueError) as e:
        print(f"{name}: unreadable JSON ({e})"); continue
    clock, util, power = smi_stats(os.path.join(runs, name + ".smi.csv"))
    for case, jc in data.get("cases", {}).items():
        for key, t in jc.items():
            if not isinstance(t, dict) or "host_wall" not in t or not key.startswith("vulkan"):
                continue
            mode = t.get("input_mode", key).split(" (")[0]
            w = t["host_wall"]; g = t.get("gpu_total", {})
            first = t.get("first_frame", {})
            steps = t.get("host_steps", {})
            kw = "off"
            if data.get("keep_warm"):
                kw = "heavy" if data.get("tuning", {}).get("keep_warm_iterations", 0) > 2048 else "on"
            tuning = data.get("tuning", {})
            pyr = tuning.get("pyramid", "levels") + ("@" + tuning["fused_tile"] if tuning.get("fused_tile") else "")
            row = [case, f"{t.get('pace_ms', 0):g}", kw, pyr, mode,
                   f"{w['mean_ms']:.3f}", f"{w['p50_ms']:.3f}", f"{w['p99_ms']:.3f}", f"{g.get('mean_ms', 0):.3f}",
                   f"{t['pyramid']['mean_ms']:.3f}", f"{t['tracking']['mean_ms']:.3f}",
                   f"{t['detection']['mean_ms']:.3f}", f"{t['matching']['mean_ms']:.3f}",
                   f"{first.get('wall_ms', 0):.3f}", f"{first.get('wall_over_p50', 0):.2f}",
                   str(t.get("dispatches_per_frame", "-")), str(t.get("barriers_per_frame", "-")),
                   str(t.get("keep_warm_dispatches", "-")), clock, util, power,
                   # host steps: the image write, and the frame's wall time less its fence wait
                   f"{steps.get('images', {}).get('mean_ms', 0):.3f}",
                   f"{steps.get('without_wait', {}).get('mean_ms', 0):.3f}"]
            rows.append(row)
# Per case: back to back, then paced by gap; keep-warm off before on; levels next to fused.
order = {"off": 0, "on": 1, "heavy": 2}
for row in sorted(rows, key=lambda r: (r[0], float(r[1]), order[r[2]], r[4], r[3])):
    print(line(row))
PY
echo "summary python rc=$?"
cat "$summary"
(cd "$OUT" && tar czf clock_runs.tar.gz runs && rm -rf runs)
ls -la "$OUT"
