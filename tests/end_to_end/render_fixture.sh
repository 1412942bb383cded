#!/usr/bin/env bash
# Builds ../shared/tools/semisynth out of tree and renders a short semi-synthetic sequence for the
# end-to-end tests: recipe (b) of its README (the real V1_01 trajectory, synthesised IMU, EuRoC
# double-sphere stereo rig, Vicon room), a window of it only.
#   render_fixture.sh SHARED_DIR WORK_DIR T_START_S T_END_S
# Prints the dataset folder on its last line. Idempotent: a finished render (stamp file with the
# same arguments) is reused, and a lock makes parallel test processes wait for one render.
set -euo pipefail
shared="$1"; work="$2"; t_start="$3"; t_end="$4"
tool="$shared/tools/semisynth"
data="$shared/data/euroc_v101_first95/mav0"
[[ -f "$tool/CMakeLists.txt" ]] || { echo "semisynth not found in $tool" >&2; exit 2; }
mkdir -p "$work"
exec 9>"$work/.lock"
flock 9
build="$work/semisynth_build"
if [[ ! -x "$build/semisynth" ]]; then
  cmake -S "$tool" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$work/semisynth_configure.log" 2>&1
  cmake --build "$build" -j2 >"$work/semisynth_build.log" 2>&1
fi
out="$work/v101_synthimu_${t_start}_${t_end}"
stamp="$out/.rendered"
args="render --gt $data/state_groundtruth_estimate0/data.csv --scene $tool/scenes/vicon_room.json --t-start $t_start --t-end $t_end --threads 2 --seed 1"
if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$args" ]]; then
  rm -rf "$out"
  # shellcheck disable=SC2086
  "$build/semisynth" $args --out "$out" >"$work/semisynth_render.log" 2>&1
  echo "$args" >"$stamp"
fi
echo "$out"
