#!/usr/bin/env bash
# Renders a sequence for the tests with the in-project simulator (`vkvio simulate`), once per set
# of arguments: a finished render (stamp file holding the same arguments) is reused, and a lock
# makes parallel test processes wait for one render instead of racing.
#   simulate_cached.sh VKVIO_BINARY OUT_DIR SIMULATE_ARGS...
# Prints OUT_DIR on its last line; the simulator's output goes to OUT_DIR.log.
set -euo pipefail
vkvio="$1"; out="$2"; shift 2
mkdir -p "$(dirname "$out")"
exec 9>"$out.lock"
flock 9
stamp="$out/.rendered"
args="$*"
if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$args" ]]; then
  rm -rf "$out"
  if ! "$vkvio" simulate "$out" "$@" --quiet >"$out.log" 2>&1; then
    echo "vkvio simulate failed ($out.log):" >&2
    tail -5 "$out.log" >&2
    exit 1
  fi
  echo "$args" >"$stamp"
fi
echo "$out"
