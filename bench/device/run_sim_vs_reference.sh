#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 13's check of the simulator against the reference tool on the whole V1_01 trajectory (143.5 s),
# which the 2-core machine cannot render with the reference tool in a session: `vkvio simulate`
# renders the same trajectory with the same rig and the same real IMU as the v101_semisynth that
# run_e2e.sh rendered, and `vkvio bench --frontends cpu` (synchronous) runs the VIO on both, one
# after the other on the same machine. Run after run_e2e.sh, in the same device call:
#   bench/device/run_sim_vs_reference.sh
# Knobs: OUT (default out/sim_vs_ref), SIM_REF_SEQ (the reference render; default run_e2e.sh's
# E2E_SEQ or /tmp/vkvio_e2e/v101_semisynth), SIM_THREADS (16), SIM_SEED (1), SIM_SKIP_REF (1: run
# the VIO on the vkvio simulate render only, when run_e2e.sh's synchronous CPU-frontend run of the
# reference render in the same call is the other row).
# Writes to $OUT: summary.txt (render time, both tables), bench_sim_vs_ref.json, sim_runs.tar.gz.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
dev="$root/.device"
OUT="${OUT:-$root/out/sim_vs_ref}"
mkdir -p "$OUT"
ref="${SIM_REF_SEQ:-${E2E_SEQ:-/tmp/vkvio_e2e/v101_semisynth}}"
own=/tmp/vkvio_sim_vs_ref/v101_vkvio_simulate
threads="${SIM_THREADS:-16}"
for need in "$dev/bin/vkvio" "$ref/calib.json" "$dev/e2e/config.json"; do
  [[ -e "$need" ]] || { echo "error: $need is missing: run run_e2e.sh first (it renders $ref) with .device carried" >&2; exit 2; }
done
export LD_LIBRARY_PATH="$dev/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export VK_DRIVER_FILES="${VK_DRIVER_FILES:-/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json}"
summary="$OUT/summary.txt"
echo "run_sim_vs_reference $(date -u +%FT%TZ) on $(hostname), $(nproc) cores" >"$summary"

t0=$SECONDS
# The reference render's calibration (the EuRoC double-sphere rig) and the real IMU it copied, so
# that only the images differ.
"$dev/bin/vkvio" simulate "$own" --calib "$ref/calib.json" --scene room \
  --trajectory "$root/data/trajectories/V101_body.csv" --imu "$root/data/trajectories/V101_imu.csv" \
  --seed "${SIM_SEED:-1}" --threads "$threads" --overwrite --quiet >"$OUT/simulate.log" 2>&1
echo "vkvio simulate rc=$? in $((SECONDS - t0)) s, $(ls "$own/mav0/cam0/data" 2>/dev/null | wc -l) frames" >>"$summary"

t1=$SECONDS
if [[ "${SIM_SKIP_REF:-0}" == 1 ]]; then
  datasets=("$own"); calibs=("$own/calib.json"); rows="vkvio simulate only"
else
  datasets=("$ref" "$own"); calibs=("$ref/calib.json" "$own/calib.json"); rows="first row: the reference render, second: vkvio simulate"
fi
"$dev/bin/vkvio" bench "${datasets[@]}" --calib "${calibs[@]}" --config "$dev/e2e/config.json" \
  --frontends cpu --out /tmp/vkvio_sim_vs_ref/bench >"$OUT/table.txt" 2>"$OUT/bench.log"
echo "bench rc=$? in $((SECONDS - t1)) s ($rows)" >>"$summary"
cp /tmp/vkvio_sim_vs_ref/bench/bench.json "$OUT/bench_sim_vs_ref.json" 2>/dev/null
tar -czf "$OUT/sim_runs.tar.gz" -C /tmp/vkvio_sim_vs_ref bench -C "$OUT" simulate.log bench.log 2>/dev/null
rm -f "$OUT/simulate.log" "$OUT/bench.log"
cat "$OUT/table.txt" >>"$summary"
cat "$summary"
