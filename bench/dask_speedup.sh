#!/usr/bin/env bash
# Speed-up of `vkvio bench --dask local:2` over `--dask local:1` (docs/scale.md): 4 synthetic
# 80-frame stereo sequences, CPU frontend, each worker count run twice, interleaved 1-2-1-2 so
# that a change of machine load hits both. Usage: bash bench/dask_speedup.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python="${VKVIO_PYTHON:-/usr/bin/python3}"
for i in 1 2 3 4; do "$python" "$root/tests/bags/make_synthetic_asl.py" "$work/seq$i" --frames 80 --seed "$i"; done
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); commit $(git -C "$root" rev-parse --short HEAD)"
for workers in 1 2 1 2; do
  start=$(date +%s.%N)
  "$build/apps/vkvio" bench "$work"/seq1 "$work"/seq2 "$work"/seq3 "$work"/seq4 --calib "$root/tests/bags/synthetic_calib.json" \
    --frontends cpu --out "$work/out_$workers" --dask "local:$workers" >"$work/log" 2>&1 || { cat "$work/log"; exit 1; }
  end=$(date +%s.%N)
  rm -rf "$work/out_$workers"
  echo "workers=$workers wall_s=$(echo "$end - $start" | bc) load=$(cut -d' ' -f1-3 /proc/loadavg)"
done
