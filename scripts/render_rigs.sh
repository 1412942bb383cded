#!/usr/bin/env bash
# Renders one semi-synthetic sequence per rig VkVIO ships a config for (data/config/<rig>.json):
# recipes (c) of shared/tools/semisynth/README.md (synthesised IMU, real EuRoC trajectories,
# textured box scenes), using the calibrations in data/calib/. See docs/rigs.md.
#
#   scripts/render_rigs.sh OUT_DIR [--short | --length S | --window S,E] [--rig NAME]... [--max-frames N]
#                          [--ss N] [--threads N]
#
#   --short         render only an 8 s window of each sequence (for tests and quick checks)
#   --length S      like --short (the same start, in a still phase), but S seconds long (≤ 14 keeps
#                   the V201 window before 16 s, where it passes the scene checks)
#   --rig NAME      only this rig (repeatable): euroc tumvi_512 odysseyplus reverbg2 index hilti5
#                   hilti_opposite (default: all)
#   --window S,E    render this window (seconds after the first GT sample) instead of the recipe's
#   --max-frames N  passed to semisynth: only the first N frames of the window
#   --ss N          semisynth supersampling (default: semisynth's, 2)
#   --threads N     semisynth render threads (default 2)
#   --tex-dirs D    semisynth's texture folder(s) (default: semisynth's, shared/data/textures)
#
# semisynth is built out of tree into OUT_DIR/semisynth_build. Each sequence goes to
# OUT_DIR/<sequence>[_short][_fN][_ssN]/ (an EuRoC ASL folder with calib.json and sequence.json).
# A finished render is reused when its arguments are unchanged (stamp file .rendered), and locks
# let parallel callers (test processes) wait for one render instead of racing. The last lines
# printed are "RIG <name> <folder>", one per rig rendered or reused.
# Finds ../shared through $VKVIO_SHARED_DIR, default ../shared beside the repository.
set -euo pipefail

usage() { sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
shared="${VKVIO_SHARED_DIR:-$repo/../shared}"

[[ $# -ge 1 && "$1" != -* ]] || usage
out_dir="$1"; shift
short=0; length=""; window=""; max_frames=""; tex_dirs=""; ss=""; threads=2; rigs=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --short) short=1 ;;
    --length) [[ $# -ge 2 && "$2" =~ ^[0-9.]+$ ]] || usage; length="$2"; shift ;;
    --rig) [[ $# -ge 2 ]] || usage; rigs+=("$2"); shift ;;
    --window) [[ $# -ge 2 && "$2" =~ ^[0-9.]+,[0-9.]+$ ]] || usage; window="$2"; shift ;;
    --max-frames) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ ]] || usage; max_frames="$2"; shift ;;
    --ss) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ ]] || usage; ss="$2"; shift ;;
    --threads) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ ]] || usage; threads="$2"; shift ;;
    --tex-dirs) [[ $# -ge 2 ]] || usage; tex_dirs="$2"; shift ;;
    -h|--help) usage ;;
    *) echo "render_rigs.sh: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done

tool="$shared/tools/semisynth"
gt_dir="$shared/data/euroc_gt_body"
calib_dir="$repo/data/calib"
[[ -f "$tool/CMakeLists.txt" ]] || { echo "render_rigs.sh: semisynth not found in $tool (set VKVIO_SHARED_DIR)" >&2; exit 2; }
[[ -d "$gt_dir" ]] || { echo "render_rigs.sh: ground truths not found in $gt_dir" >&2; exit 2; }

# rig | sequence name | GT | calibration (data/calib) | scene | recipe window + extra args | short window
# Full windows follow recipes (c). Short windows start in a still phase of the trajectory where
# there is one (MH01 is still from 19 s to 43 s, V101 until 4 s, V201 until 3 s), so a VIO can
# initialise, and then move for ~5 s. V201 before 16 s passes the scene checks (the recipe's
# 20-100 s window avoids a crate at 105 s).
rig_table=$(cat <<'EOF'
euroc|euroc_ds_mh01|MH01_body.csv|basalt_euroc_ds_calib.json|machine_hall.json||--t-start 40 --t-end 48
tumvi_512|tumvi_v101|V101_body.csv|basalt_tumvi_512_ds_calib.json|vicon_room.json||--t-start 1 --t-end 9
odysseyplus|odysseyplus_v101|V101_body.csv|monadofork_odysseyplus_kb4_calib.json|vicon_room.json||--t-start 1 --t-end 9
reverbg2|reverbg2_v201|V201_body.csv|monadofork_reverbg2v2_calib.json|vicon_room.json|--t-start 20 --t-end 100|--t-start 1 --t-end 9
index|index_mh01|MH01_body.csv|monadofork_msdmi_calib.json|machine_hall.json||--t-start 40 --t-end 48
hilti5|hilti5_mh01|MH01_body.csv|monadofork_hilti_ds_calib.json|machine_hall.json||--t-start 40 --t-end 48
hilti_opposite|hilti34_v101|V101_body.csv|monadofork_hilti_ds_calib.json|vicon_room.json|--cams 3,4|--cams 3,4 --t-start 1 --t-end 9
EOF
)

known_rigs=$(cut -d'|' -f1 <<<"$rig_table" | tr '\n' ' ')
if [[ ${#rigs[@]} -eq 0 ]]; then read -r -a rigs <<<"$known_rigs"; fi
for r in "${rigs[@]}"; do
  grep -q "^$r|" <<<"$rig_table" || { echo "render_rigs.sh: unknown rig '$r' (known: $known_rigs)" >&2; exit 2; }
done

mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"
build="$out_dir/semisynth_build"
ss_bin="$build/semisynth"
(
  flock 9
  if [[ ! -x "$ss_bin" ]]; then
    echo "building semisynth into $build" >&2
    cmake -S "$tool" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$out_dir/semisynth_configure.log" 2>&1 ||
      { echo "render_rigs.sh: configuring semisynth failed, see $out_dir/semisynth_configure.log" >&2; exit 1; }
    cmake --build "$build" -j2 >"$out_dir/semisynth_build.log" 2>&1 ||
      { echo "render_rigs.sh: building semisynth failed, see $out_dir/semisynth_build.log" >&2; exit 1; }
  fi
) 9>"$out_dir/.build.lock"

results=()
for r in "${rigs[@]}"; do
  IFS='|' read -r _ name gt calib scene full_args short_args < <(grep "^$r|" <<<"$rig_table")
  window_args="$full_args"; suffix=""
  if [[ $short -eq 1 ]]; then window_args="$short_args"; suffix="_short"; fi
  if [[ -n "$length" ]]; then
    start=$(sed -E 's/.*--t-start ([0-9.]+).*/\1/' <<<"$short_args")
    end=$(awk -v s="$start" -v l="$length" 'BEGIN { print s + l }')
    window_args="$(sed -E 's/--t-(start|end) [0-9.]+//g' <<<"$short_args") --t-start $start --t-end $end"
    suffix="_l$length"
  fi
  if [[ -n "$window" ]]; then
    # keep the recipe's other arguments (--cams), replace its window
    window_args="$(sed -E 's/--t-(start|end) [0-9.]+//g' <<<"$short_args") --t-start ${window%,*} --t-end ${window#*,}"
    suffix="_w${window/,/-}"
  fi
  extra=""
  if [[ -n "$max_frames" ]]; then extra+=" --max-frames $max_frames"; suffix+="_f$max_frames"; fi
  if [[ -n "$ss" ]]; then extra+=" --ss $ss"; suffix+="_ss$ss"; fi
  if [[ -n "$tex_dirs" ]]; then extra+=" --tex-dirs $tex_dirs"; fi
  seq_dir="$out_dir/$name$suffix"
  args="render --gt $gt_dir/$gt --calib $calib_dir/$calib --scene $tool/scenes/$scene $window_args$extra --seed 1"
  (
    flock 9
    stamp="$seq_dir/.rendered"
    if [[ -f "$stamp" && "$(cat "$stamp")" == "$args" ]]; then
      echo "$r: reusing $seq_dir" >&2
    else
      rm -rf "$seq_dir"
      echo "$r: rendering $seq_dir" >&2
      log="$out_dir/$name$suffix.log"
      # shellcheck disable=SC2086
      if ! "$ss_bin" $args --threads "$threads" --out "$seq_dir" >"$log" 2>&1; then
        echo "render_rigs.sh: semisynth failed for $r, see $log:" >&2
        tail -5 "$log" >&2
        exit 1
      fi
      tail -2 "$log" >&2
      echo "$args" >"$stamp"
    fi
  ) 9>"$out_dir/.$name$suffix.lock"
  results+=("RIG $r $seq_dir")
done
printf '%s\n' "${results[@]}"
