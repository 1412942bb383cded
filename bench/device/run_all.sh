#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The GPU-machine measurements of issues 19 and 25 in one or two device calls, for when the lent
# machine comes seldom and its time is short (30 min a session):
#   PART=headline    run_headline.sh (vkvio simulate of the whole V1_01 there, compare_basalt.sh:
#                    cpu, vulkan and lite, synchronous and threaded, against upstream Basalt with 16
#                    threads; the Vulkan parity tests; frontend_vulkan_bench), then the Vulkan
#                    frontend in the pipeline with --gpu-keep-warm (vkvio bench, sync and threaded),
#                    with the SM clock sampled during each (nvidia-smi, read-only);
#   PART=backend_fe  the backend alone (run_backend_replay.sh --record on the same render, 1-16
#                    threads, this build and main's) and the frontend at the GPU's own clock
#                    (run_frontend_clock.sh: back to back and paced, keep-warm off and on, EuRoC,
#                    2x1440x1080 and its 4x pixels);
#   PART=all         both (about 10 min on a 16-core host: over one call's limit; use two calls on
#                    the warm machine, which keeps /tmp between calls: the second reuses the render);
#   PART=one         both in one call of under 10 min when only one can be had: no
#                    frontend_vulkan_bench in the headline (the clock runs cover the frontend), keep-warm
#                    threaded only, and the backend replay of this build only (no older binary).
# Here, where the build and ../shared are (the .device/ folder is emptied by collect_libs.sh):
#   bench/device/collect_libs.sh --no-validation-layer && bench/device/run_headline.sh --collect
#   cmake --build build --target backend_replay
#   NO_BASALT=1 VKVIO_BIN=build/apps/vkvio bench/device/run_backend_replay.sh --collect - - BASE_BIN
#   (BASE_BIN: an older build of backend_replay to time beside this one, e.g. main's)
# There, .device carried:  PART=headline bench/device/run_all.sh; then PART=backend_fe ...
# Writes $OUT/headline/, $OUT/backend/, $OUT/fe_clock/ (each a summary and one archive).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
dev=$root/.device
O=${OUT:-$root/out/all}
part=${PART:-all}
if [[ $part == one ]]; then
  export HEAD_SKIP_FE=1 KW_MODES=threaded
  [[ -x $dev/backend/bin/backend_replay_base ]] && mv "$dev/backend/bin/backend_replay_base" /tmp/
  part=all
fi
seq=/tmp/vkvio_headline/v101
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json}

# The Vulkan frontend inside the pipeline with the keep-warm dispatch, and the SM clock meanwhile.
keep_warm_runs() {
  local kw=$O/headline/keep_warm
  mkdir -p "$kw"
  for mode in ${KW_MODES:-sync threaded}; do
    local args=("$seq" --calib "$seq/calib.json" --config data/config/upstream/basalt_euroc_config.json
                --frontends vulkan --gpu-keep-warm --out "/tmp/vkvio_kw_$mode")
    [[ $mode == threaded ]] && args+=(--threaded)
    local sampler=""
    if command -v nvidia-smi >/dev/null; then
      nvidia-smi --query-gpu=timestamp,clocks.sm,utilization.gpu,power.draw --format=csv,noheader,nounits -lms 100 \
        >"$kw/clock_$mode.csv" 2>/dev/null &
      sampler=$!
    fi
    LD_LIBRARY_PATH="$dev/lib" timeout "${T_KW:-120}" "$dev/bin/vkvio" bench "${args[@]}" >"$kw/table_$mode.txt" 2>"$kw/bench_$mode.log"
    echo "keep-warm $mode rc=$?" >>"$kw/summary.txt"
    [[ -n "$sampler" ]] && { kill "$sampler" 2>/dev/null; wait "$sampler" 2>/dev/null; }
    cat "$kw/table_$mode.txt" >>"$kw/summary.txt"
    if [[ -s "$kw/clock_$mode.csv" ]]; then
      python3 -c "import csv,statistics,sys; c=[float(r[1]) for r in csv.reader(open(sys.argv[1])) if len(r)>3]; print('SM clock median', statistics.median(c), 'MHz over', len(c), 'samples')" \
        "$kw/clock_$mode.csv" >>"$kw/summary.txt" 2>&1
    fi
  done
}

if [[ $part == headline || $part == all ]]; then
  OUT=$O/headline T_COMPARE=${T_COMPARE:-330} bench/device/run_headline.sh
  [[ -f $seq/mav0/cam0/data.csv ]] && keep_warm_runs
  cat "$O/headline/keep_warm/summary.txt" 2>/dev/null
fi

if [[ $part == backend_fe || $part == all ]]; then
  if [[ ! -f $seq/mav0/cam0/data.csv ]]; then  # a fresh machine: render again
    mkdir -p "$(dirname "$seq")"
    LD_LIBRARY_PATH="$dev/lib" "$dev/bin/vkvio" simulate "$seq" --trajectory data/trajectories/V101_body.csv \
      --imu data/trajectories/V101_imu.csv --scene room --seed 1 --overwrite --quiet >/tmp/render_again.log 2>&1
  fi
  [[ -z ${SKIP_BACKEND:-} ]] &&  # SKIP_BACKEND=1: the frontend clock runs only (the replay was had)
    OUT=$O/backend BACKEND_REPEATS=${BACKEND_REPEATS:-1} timeout "${T_BACKEND:-330}" bench/device/run_backend_replay.sh --record "$seq"
  # run_frontend_clock.sh reads .device_fe/: made here from what .device carries and data/.
  fe=$root/.device_fe
  mkdir -p "$fe/bin" "$fe/shared/data/textures"
  cp "$dev/bin/frontend_vulkan_bench" "$fe/bin/" && rm -rf "$fe/lib" && cp -r "$dev/lib" "$fe/lib"
  for cam in cam0 cam1; do
    mkdir -p "$fe/shared/data/euroc_v101_first95/mav0/$cam/data"
    cp data/euroc_v101_frames/mav0/$cam/data/*.png "$fe/shared/data/euroc_v101_first95/mav0/$cam/data/"
  done
  cp "$dev"/shared/data/textures/*.png "$fe/shared/data/textures/" 2>/dev/null
  OUT=$O/fe_clock FE_CASES=euroc_2x752x480 FE_KEEP_WARM="off on" timeout 150 bench/device/run_frontend_clock.sh
  OUT=$O/fe_clock_big FE_CASES="synthetic_2x1440x1080 synthetic_2x2880x2160" FE_PACES=0 FE_KEEP_WARM=off \
    timeout 120 bench/device/run_frontend_clock.sh
  cat "$O/fe_clock/summary.txt" "$O/fe_clock_big/summary.txt" 2>/dev/null
fi
(cd "$O" && tar czf all.tar.gz $(ls -d headline backend fe_clock fe_clock_big 2>/dev/null)) && ls -la "$O"
