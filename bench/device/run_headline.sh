#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 15's headline and issue 13's simulator check in one device call, for when the lent machine
# comes seldom: run_e2e.sh (v101_semisynth rendered there, vkvio bench synchronous and threaded with
# cpu, vulkan and the lite preset), then run_sim_vs_reference.sh (the same trajectory rendered by
# vkvio simulate, the VIO on it), then frontend_vulkan_bench (the frontend alone; real EuRoC frames
# from .device/fe_shared). Everything comes back in one archive, $OUT/all.tar.gz.
# Here: collect_libs.sh, run_rigs.sh --collect, run_e2e.sh --collect, and .device/fe_shared/data
# (euroc_v101_first95/mav0/cam{0,1}/data with some real frames, textures -> ../../rigs/textures).
# Knobs: SKIP_SIM=1, T_E2E, T_TESTS, T_SIM, T_FE (seconds each step may take), FE_N, FE_CPU (frontend bench frames).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
S=$root/out/v101_semisynth
O=${OUT:-$root/out/headline}
mkdir -p "$root/out" "$O/fe"
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json}
OUT=$O/e2e E2E_SEQ=$S timeout "${T_E2E:-360}" bench/device/run_e2e.sh; echo "e2e rc=$?"
# The Vulkan frontend's parity tests (CPU = Vulkan) on this GPU, with the packed detection cells of
# the lite preset; their real frames are data/ of the source tree compiled in (VKVIO_SOURCE_DIR).
mkdir -p "$O/tests"
src_dir=$(cat .device/source_dir.txt 2>/dev/null)  # written by collect_libs.sh
[[ -n "$src_dir" && ! -e "$src_dir" ]] && mkdir -p "$(dirname "$src_dir")" && ln -s "$root" "$src_dir"
LD_LIBRARY_PATH=.device/lib VKVIO_TEST_NO_VALIDATION=1 timeout "${T_TESTS:-45}" .device/bin/vkvio_frontend_vulkan_tests \
  >"$O/tests/frontend_vulkan_tests.log" 2>&1
echo "vkvio_frontend_vulkan_tests rc=$? (source dir ${src_dir:-unknown})"
grep -E "^\[  (PASSED|FAILED|SKIPPED) |points, same decision|keypoints in both" "$O/tests/frontend_vulkan_tests.log" | sort -u | head -30
if [[ "${SKIP_SIM:-0}" != 1 ]]; then
  OUT=$O/sim SIM_REF_SEQ=$S SIM_SKIP_REF=1 timeout "${T_SIM:-80}" bench/device/run_sim_vs_reference.sh; echo "sim rc=$?"
fi
VKVIO_SHARED_DIR=.device/fe_shared LD_LIBRARY_PATH=.device/lib timeout "${T_FE:-40}" .device/bin/frontend_vulkan_bench \
  --frames "${FE_N:-500}" --warmup 50 --cpu-frames "${FE_CPU:-60}" --json "$O/fe/bench.json" >"$O/fe/bench.txt" 2>&1
echo "fe rc=$?"
grep -E "vk in-place8|vk copy|cpu " "$O/fe/bench.txt" | head -40
cd "$O" && tar czf all.tar.gz $(ls -d e2e sim fe tests 2>/dev/null) && rm -rf e2e sim fe tests
ls -la "$O"
