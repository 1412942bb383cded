#!/usr/bin/env bash
# The paper's runtime/accuracy table (Table III columns) over the six rigs VkVIO ships a config
# for: renders (or reuses) one semisynth sequence per rig with scripts/render_rigs.sh, runs
# `vkvio bench` on each with the rig's data/config/<rig>.json and both frontends, and writes the
# table with rows ordered by pixels per frame, plus the per-camera counts. See docs/rigs.md.
#
#   scripts/bench_rigs.sh OUT_DIR [--seq-dir DIR] [--short | --window S,E] [--rig NAME]...
#                         [--frontends cpu,vulkan] [--vkvio PATH] [--threads N] [--ss N]
#
#   --seq-dir DIR    where the renders live / go (default OUT_DIR/seq)
#   --short          the 8 s windows of render_rigs.sh (default: --short)
#   --window S,E     render this window of every rig's trajectory instead (render_rigs.sh --window)
#   --rig NAME       only these rigs (repeatable; default the six: euroc tumvi_512 odysseyplus
#                    reverbg2 index hilti_opposite)
#   --frontends L    passed to vkvio bench (default cpu,vulkan; Vulkan on lavapipe needs
#                    VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
#   --vkvio PATH     the vkvio binary (default build/apps/vkvio)
#   --threads N      semisynth render threads (default 2)
#   --ss N           semisynth supersampling (default: semisynth's, 2)
#
# Writes OUT_DIR/runs/<rig>/ (vkvio bench output per rig), OUT_DIR/table.txt, table.md,
# cameras.txt, bench.json (vkvio table over all runs). Renders need ../shared (VKVIO_SHARED_DIR).
set -euo pipefail

usage() { sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[[ $# -ge 1 && "$1" != -* ]] || usage
out_dir="$1"; shift
seq_dir=""; window=""; frontends="cpu,vulkan"; vkvio="$repo/build/apps/vkvio"; threads=2; ss=""; rigs=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seq-dir) [[ $# -ge 2 ]] || usage; seq_dir="$2"; shift ;;
    --short) window="" ;;
    --window) [[ $# -ge 2 ]] || usage; window="$2"; shift ;;
    --rig) [[ $# -ge 2 ]] || usage; rigs+=("$2"); shift ;;
    --frontends) [[ $# -ge 2 ]] || usage; frontends="$2"; shift ;;
    --vkvio) [[ $# -ge 2 ]] || usage; vkvio="$2"; shift ;;
    --threads) [[ $# -ge 2 ]] || usage; threads="$2"; shift ;;
    --ss) [[ $# -ge 2 ]] || usage; ss="$2"; shift ;;
    -h|--help) usage ;;
    *) echo "bench_rigs.sh: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done
[[ ${#rigs[@]} -gt 0 ]] || rigs=(euroc tumvi_512 odysseyplus reverbg2 index hilti_opposite)
[[ -x "$vkvio" ]] || { echo "bench_rigs.sh: $vkvio not found; build it: cmake --build build --target vkvio" >&2; exit 2; }
mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"
seq_dir="${seq_dir:-$out_dir/seq}"

render_args=("$seq_dir" --threads "$threads")
if [[ -n "$window" ]]; then render_args+=(--window "$window"); else render_args+=(--short); fi
[[ -z "$ss" ]] || render_args+=(--ss "$ss")
for r in "${rigs[@]}"; do render_args+=(--rig "$r"); done
# render_rigs.sh prints "RIG <name> <folder>" per rig on its last lines.
mapfile -t rendered < <(nice -n 10 "$repo/scripts/render_rigs.sh" "${render_args[@]}" | grep '^RIG ')

run_dirs=()
for line in "${rendered[@]}"; do
  read -r _ rig seq <<<"$line"
  echo "== $rig: $seq" >&2
  "$vkvio" bench "$seq" --calib "$seq/calib.json" --config "$repo/data/config/$rig.json" \
    --frontends "$frontends" --out "$out_dir/runs/$rig" >"$out_dir/runs_$rig.log" 2>&1 ||
    { echo "bench_rigs.sh: vkvio bench failed for $rig, see $out_dir/runs_$rig.log" >&2; tail -5 "$out_dir/runs_$rig.log" >&2; exit 1; }
  for d in "$out_dir/runs/$rig"/*/; do [[ -f "$d/summary.json" ]] && run_dirs+=("$d"); done
done

"$vkvio" table "${run_dirs[@]}" --out "$out_dir" | tee "$out_dir/table_and_cameras.txt"
"$vkvio" table "${run_dirs[@]}" --markdown >"$out_dir/table.md"
echo "wrote $out_dir/table.txt, table.md, cameras.txt, bench.json" >&2
