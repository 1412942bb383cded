#!/usr/bin/env bash
# Renders one frame of each scene and rig with `vkvio simulate` and writes the downscaled mosaics
# docs/simulate.md shows (docs/images/sim_*.png).
#   bash docs/images/make_sim_images.sh [VKVIO_BINARY]   (default: build/apps/vkvio)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
vkvio="${1:-$root/build/apps/vkvio}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
one() {  # NAME SCALE SIMULATE_ARGS...
  local name="$1" scale="$2"; shift 2
  "$vkvio" simulate "$work/$name" --max-frames 1 --quiet "$@" >/dev/null
  local pngs=()
  for cam in "$work/$name"/mav0/cam*; do pngs+=("$(ls "$cam"/data/*.png | head -1)"); done
  python3 "$root/docs/images/png_mosaic.py" "$root/docs/images/sim_$name.png" "$scale" "${pngs[@]}"
  echo "docs/images/sim_$name.png"
}
one room_euroc 2 --trajectory V101_body.csv --t-start 40
one hall_euroc 2 --trajectory MH01_body.csv --scene hall --t-start 60
one tumvi_walk 2 --calib basalt_tumvi_512_ds_calib.json --trajectory walk --t-start 6
one odysseyplus_figure8 2 --calib monadofork_odysseyplus_kb4_calib.json --trajectory figure8 --t-start 8
one reverbg2_v201 3 --calib monadofork_reverbg2v2_calib.json --trajectory V201_body.csv --t-start 10
one index_mh01 3 --calib monadofork_msdmi_calib.json --trajectory MH01_body.csv --scene hall --t-start 60
one hilti_drive 3 --calib monadofork_hilti_ds_calib.json --trajectory drive --scene hall --t-start 6
