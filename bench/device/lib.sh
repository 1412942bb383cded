# SPDX-License-Identifier: BSD-3-Clause
# shellcheck shell=bash
# Shell functions the bench/device scripts share; sourced (`source "$root/bench/device/lib.sh"`).

# copy_dependencies BINARY LIB_DIR [ALSO_DIR]
# Copies every shared library BINARY loads (from `ldd`) into LIB_DIR, except the glibc core the lent
# machine has anyway (libc, libm, libpthread, libdl, librt, libresolv, ld-linux) and a library
# already in LIB_DIR or in ALSO_DIR (a folder that is on LD_LIBRARY_PATH there too).
copy_dependencies() {
  local binary="$1" lib_dir="$2" also_dir="${3:-}"
  ldd "$binary" | awk '/=> \// {print $3}' | while read -r lib; do
    local name
    name=$(basename "$lib")
    case "$name" in
      libc.so.*|libm.so.*|libpthread.so.*|libdl.so.*|librt.so.*|libresolv.so.*|ld-linux*) continue ;;
    esac
    [[ -e "$lib_dir/$name" ]] && continue
    [[ -n "$also_dir" && -e "$also_dir/$name" ]] && continue
    cp -L "$lib" "$lib_dir/$name"
  done
}

# machine_header NAME: the first lines of a device script's summary: NAME, the time, host and
# commit, the CPU and its core count, and the GPU with its clocks (none where nvidia-smi is absent).
machine_header() {
  echo "$1 $(date -u +%FT%TZ) on $(hostname), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-) x $(nproc)"
  (nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv,noheader 2>/dev/null || true)
}
