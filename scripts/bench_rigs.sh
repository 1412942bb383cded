#!/usr/bin/env bash
# The paper's runtime/accuracy table (Table III columns) over the six rigs VkVIO ships a config
# for: renders (or reuses) one semisynth sequence per rig with scripts/render_rigs.sh, runs
# `vkvio bench` on each with the rig's data/config/<rig>.json and both frontends, and writes the
# table with rows ordered by pixels per frame, plus the per-camera counts. See docs/rigs.md.
#
#   scripts/bench_rigs.sh OUT_DIR [--seq-dir DIR] [--short | --length S | --window S,E] [--rig NAME]...
#                         [--frontends cpu,vulkan] [--vkvio PATH] [--threads N] [--ss N]
#                         [--tex-dirs D] [--budget-s N]
#
#   --seq-dir DIR    where the renders live / go (default OUT_DIR/seq)
#   --short          the 8 s windows of render_rigs.sh (the default)
#   --length S       render_rigs.sh --length: the short windows' start, S seconds long
#   --window S,E     render this window of every rig's trajectory instead (render_rigs.sh --window)
#   --rig NAME       only these rigs (repeatable; default the six, fewest pixels first: tumvi_512
#                    odysseyplus euroc hilti_opposite reverbg2 index)
#   --frontends L    passed to vkvio bench (default cpu,vulkan; Vulkan on lavapipe needs
#                    VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
#   --vkvio PATH     the vkvio binary (default build/apps/vkvio)
#   --threads N      semisynth render threads (default 2)
#   --ss N           semisynth supersampling (default: semisynth's, 2)
#   --tex-dirs D     semisynth texture folder (default: semisynth's)
#   --budget-s N     start no further rig once N seconds have passed (the table covers the rigs done)
#
# Each rig is rendered and then benchmarked before the next, so a run cut short still has a table
# of the rigs done. Writes OUT_DIR/runs/<rig>/ (vkvio bench output per rig), OUT_DIR/table.txt,
# table.md, cameras.txt, bench.json (vkvio table over all runs). Renders need ../shared
# (VKVIO_SHARED_DIR) unless they exist already.
set -euo pipefail

usage() { sed -n '2,29p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[[ $# -ge 1 && "$1" != -* ]] || usage
out_dir="$1"; shift
seq_dir=""; window_args=(--short); frontends="cpu,vulkan"; vkvio="$repo/build/apps/vkvio"; budget_s=0
render_extra=(--threads 2); rigs=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seq-dir) [[ $# -ge 2 ]] || usage; seq_dir="$2"; shift ;;
    --short) window_args=(--short) ;;
    --length) [[ $# -ge 2 ]] || usage; window_args=(--length "$2"); shift ;;
    --window) [[ $# -ge 2 ]] || usage; window_args=(--window "$2"); shift ;;
    --rig) [[ $# -ge 2 ]] || usage; rigs+=("$2"); shift ;;
    --frontends) [[ $# -ge 2 ]] || usage; frontends="$2"; shift ;;
    --vkvio) [[ $# -ge 2 ]] || usage; vkvio="$2"; shift ;;
    --threads|--ss|--tex-dirs) [[ $# -ge 2 ]] || usage; render_extra+=("$1" "$2"); shift ;;
    --budget-s) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ ]] || usage; budget_s="$2"; shift ;;
    -h|--help) usage ;;
    *) echo "bench_rigs.sh: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done
[[ ${#rigs[@]} -gt 0 ]] || rigs=(tumvi_512 odysseyplus euroc hilti_opposite reverbg2 index)
[[ -x "$vkvio" ]] || { echo "bench_rigs.sh: $vkvio not found; build it: cmake --build build --target vkvio" >&2; exit 2; }
mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"
seq_dir="${seq_dir:-$out_dir/seq}"

started=$SECONDS
run_dirs=()
skipped=()
for rig in "${rigs[@]}"; do
  if [[ $budget_s -gt 0 && $((SECONDS - started)) -ge $budget_s ]]; then skipped+=("$rig"); continue; fi
  t0=$SECONDS
  # render_rigs.sh prints "RIG <name> <folder>" on its last line.
  line=$(nice -n 10 "$repo/scripts/render_rigs.sh" "$seq_dir" "${window_args[@]}" "${render_extra[@]}" --rig "$rig" |
         grep '^RIG ' | tail -1)
  seq=${line#"RIG $rig "}
  t1=$SECONDS
  "$vkvio" bench "$seq" --calib "$seq/calib.json" --config "$repo/data/config/$rig.json" \
    --frontends "$frontends" --out "$out_dir/runs/$rig" >"$out_dir/runs_$rig.log" 2>&1 ||
    { echo "bench_rigs.sh: vkvio bench failed for $rig, see $out_dir/runs_$rig.log" >&2; tail -5 "$out_dir/runs_$rig.log" >&2; exit 1; }
  echo "== $rig: $seq (render $((t1 - t0)) s, bench $((SECONDS - t1)) s)" >&2
  for d in "$out_dir/runs/$rig"/*/; do [[ -f "$d/summary.json" ]] && run_dirs+=("$d"); done
done
[[ ${#skipped[@]} -eq 0 ]] || echo "bench_rigs.sh: budget of $budget_s s spent, skipped: ${skipped[*]}" | tee "$out_dir/skipped.txt" >&2
[[ ${#run_dirs[@]} -gt 0 ]] || { echo "bench_rigs.sh: no run finished" >&2; exit 1; }

"$vkvio" table "${run_dirs[@]}" --out "$out_dir" | tee "$out_dir/table_and_cameras.txt"
"$vkvio" table "${run_dirs[@]}" --markdown >"$out_dir/table.md"
echo "wrote $out_dir/table.txt, table.md, cameras.txt, bench.json" >&2
