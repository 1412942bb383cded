#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 25's headline in one device call: VkVIO against upstream Basalt on the same machine, the
# same frames and the same config, by bench/compare_basalt.sh (which also samples the GPU clock
# with nvidia-smi during each run, read-only), then the Vulkan frontend's parity tests on this GPU,
# then frontend_vulkan_bench (the frontend alone). Everything comes back in $OUT/all.tar.gz, and the
# comparison table is printed.
#   1. `vkvio simulate` of the whole V1_01 (EuRoC double-sphere rig, room, the real V1_01 IMU of
#      data/trajectories/, seed 1, 2871 frames), 16 threads: the sequence of the reference figures
#      in ../shared/tools/basalt/README.md;
#   2. compare_basalt.sh on it: vkvio bench with the cpu and vulkan frontends and the lite preset,
#      synchronous and threaded; Basalt's basalt_vio and basalt_frontend_timing with 16 threads,
#      once; Basalt's EuRoC config (data/config/upstream/basalt_euroc_config.json) for both;
#   3. vkvio_frontend_vulkan_tests; 4. frontend_vulkan_bench (real EuRoC frames, .device/shared).
# With RUN_E2E=1 also the older run_e2e.sh (semisynth render) and run_sim_vs_reference.sh.
#
# Here, where the build and ../shared are:
#   bench/device/collect_libs.sh --no-validation-layer   # .device/bin, lib, shared (real frames for
#                                              # the tests and the FE bench); empties .device first;
#                                              # the layer (22 MB) would not fit beside Basalt
#   bench/device/run_headline.sh --collect     # adds .device/basalt.tgz (~10 MB: Basalt packed)
#   du -sh --apparent-size .device             # 43 MB (2026-12-22); the carry limit is 64 MiB
# On the lent machine, .device carried:
#   bench/device/run_headline.sh
# Knobs: OUT, HEAD_T_END (render only the first S seconds of V1_01; default all), HEAD_THREADS (16),
# HEAD_MODES (sync,threaded; also waited = threaded with --prediction-wait; kwsync, kwthreaded =
# with --gpu-keep-warm), HEAD_RUNS (compare_basalt --runs list instead of cpu,vulkan x HEAD_MODES), T_DECODE, T_COMPARE,
# T_TESTS, T_FE (seconds each step may take), FE_N, FE_CPU,
# RUN_E2E (0), HEAD_SKIP_FE (1: no frontend_vulkan_bench), VK_DRIVER_FILES (default: the NVIDIA ICD).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
source "$root/bench/device/lib.sh"
cd "$root"
dev=$root/.device

if [[ "${1:-}" == "--collect" ]]; then
  set -e
  shared="${VKVIO_SHARED_DIR:-$root/../shared}"
  [[ -x "$shared/tools/basalt/run.sh" ]] || { echo "error: $shared/tools/basalt/run.sh not found" >&2; exit 2; }
  mkdir -p "$dev"
  tar -czf "$dev/basalt.tgz.tmp" -C "$shared/tools" basalt && mv "$dev/basalt.tgz.tmp" "$dev/basalt.tgz"
  du -sh "$dev"/* "$dev"
  exit 0
fi

O=${OUT:-$root/out/headline}
mkdir -p "$O/fe" "$O/tests"
for need in "$dev/bin/vkvio" "$dev/basalt.tgz"; do
  [[ -e "$need" ]] || { echo "error: $need is missing: run collect_libs.sh and run_headline.sh --collect here, and carry .device" >&2; exit 2; }
done
export LD_LIBRARY_PATH="$dev/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json}
threads=${HEAD_THREADS:-16}
work=/tmp/vkvio_headline
mkdir -p "$work"
summary=$O/summary.txt
machine_header run_headline >"$summary"

tar -xzf "$dev/basalt.tgz" -C "$work" || { echo "error: cannot unpack $dev/basalt.tgz" >&2; exit 2; }
seq=$work/v101
t0=$SECONDS
"$dev/bin/vkvio" simulate "$seq" --trajectory data/trajectories/V101_body.csv --imu data/trajectories/V101_imu.csv \
  --scene room --seed 1 --threads "$threads" --overwrite --quiet ${HEAD_T_END:+--t-end "$HEAD_T_END"} >"$O/render.log" 2>&1
echo "render rc=$? in $((SECONDS - t0)) s: $(tail -1 "$O/render.log")" >>"$summary"

# The reader alone (PNG decoding of the render, 1, 2 and 4 threads and the automatic count): the
# ceiling of every run's FPS below.
if [[ -x "$dev/bin/decode_bench" ]]; then
  timeout "${T_DECODE:-60}" "$dev/bin/decode_bench" "$seq" --threads 1,2,4,0 --max-frames 600 --repeats 1 >"$O/decode.txt" 2>&1
  echo "decode_bench rc=$?" >>"$summary"
  cat "$O/decode.txt" >>"$summary"
fi

t1=$SECONDS
# HEAD_RUNS (compare_basalt --runs, e.g. sync:vulkan,kwsync:vulkan) replaces frontends x modes.
which_runs=(--frontends cpu,vulkan --modes "${HEAD_MODES:-sync,threaded}")
[[ -n "${HEAD_RUNS:-}" ]] && which_runs=(--runs "$HEAD_RUNS")
COMPARE_RUN_TIMEOUT_S=${COMPARE_RUN_TIMEOUT_S:-100} timeout "${T_COMPARE:-420}" bench/compare_basalt.sh "$seq" --vkvio "$dev/bin/vkvio" --basalt "$work/basalt" \
  "${which_runs[@]}" --lite --threads "$threads" --out "$O/compare" >"$O/compare.txt" 2>"$O/compare.log"
echo "compare_basalt rc=$? in $((SECONDS - t1)) s" >>"$summary"

# The Vulkan frontend's parity tests (CPU = Vulkan) on this GPU; their real frames are data/ of the
# source tree compiled in (VKVIO_SOURCE_DIR).
src_dir=$(cat "$dev/source_dir.txt" 2>/dev/null)  # written by collect_libs.sh
[[ -n "$src_dir" && ! -e "$src_dir" ]] && mkdir -p "$(dirname "$src_dir")" && ln -s "$root" "$src_dir"
if [[ -x "$dev/bin/vkvio_frontend_vulkan_tests" ]]; then
  VKVIO_TEST_NO_VALIDATION=1 timeout "${T_TESTS:-45}" "$dev/bin/vkvio_frontend_vulkan_tests" >"$O/tests/frontend_vulkan_tests.log" 2>&1
  echo "vkvio_frontend_vulkan_tests rc=$? (source dir ${src_dir:-unknown})" >>"$summary"
  grep -E "^\[  (PASSED|FAILED|SKIPPED) " "$O/tests/frontend_vulkan_tests.log" | sort -u | head -20 >>"$summary"
fi
if [[ -x "$dev/bin/frontend_vulkan_bench" && "${HEAD_SKIP_FE:-0}" != 1 ]]; then
  VKVIO_SHARED_DIR=$dev/shared timeout "${T_FE:-40}" "$dev/bin/frontend_vulkan_bench" \
    --frames "${FE_N:-500}" --warmup 50 --cpu-frames "${FE_CPU:-60}" --json "$O/fe/bench.json" >"$O/fe/bench.txt" 2>&1
  echo "frontend_vulkan_bench rc=$?" >>"$summary"
  grep -E "vk in-place8|vk copy|cpu " "$O/fe/bench.txt" | head -20 >>"$summary"
fi
if [[ "${RUN_E2E:-0}" == 1 ]]; then
  OUT=$O/e2e E2E_SEQ=$work/v101_semisynth timeout "${T_E2E:-360}" bench/device/run_e2e.sh; echo "e2e rc=$?" >>"$summary"
  OUT=$O/sim SIM_REF_SEQ=$work/v101_semisynth SIM_SKIP_REF=1 timeout "${T_SIM:-80}" bench/device/run_sim_vs_reference.sh
  echo "sim rc=$?" >>"$summary"
fi
cat "$summary" "$O/compare.txt"
# At most 8 files come back from a device run: the run folders, the logs and the clock samples
# travel in one archive.
(cd "$O" && tar czf all.tar.gz $(ls -d compare compare.log render.log fe tests e2e sim 2>/dev/null) &&
  rm -rf compare render.log fe tests e2e sim compare.log)
ls -la "$O"
