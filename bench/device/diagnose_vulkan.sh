#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Why the Vulkan frontend finds no driver on the lent machine, and an ICD file that works: prints
# what is there (ICD .json files, the NVIDIA user-space libraries, the loader's own view) and
# writes the first ICD path with which `vkvio devices` lists a GPU to $OUT/vk_driver_files.txt.
# Read-only on the machine; run it before run_all.sh when a run reported VK_ERROR_INCOMPATIBLE_DRIVER.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
dev=$root/.device
O=${OUT:-/tmp}
echo "== ICD files"
cands=()
for d in /usr/local/nvidia/share/vulkan/icd.d /usr/share/vulkan/icd.d /etc/vulkan/icd.d /usr/local/share/vulkan/icd.d; do
  ls -la "$d" 2>/dev/null
  for f in "$d"/*.json; do [[ -f $f ]] && { echo "-- $f"; cat "$f"; cands+=("$f"); }; done
done
while IFS= read -r f; do [[ " ${cands[*]} " == *" $f "* ]] || { cands+=("$f"); echo "found $f"; }; done < <(find / -xdev -name '*nvidia*icd*.json' 2>/dev/null | head -5)
echo "== NVIDIA libraries"
ldconfig -p | grep -i -E 'GLX_nvidia|nvidia-gpucomp|nvidia-glcore|libvulkan' | head
find / -xdev -name 'libGLX_nvidia.so*' 2>/dev/null | head -5
LD_LIBRARY_PATH="$dev/lib" ldd /usr/local/nvidia/lib64/libGLX_nvidia.so.0 2>&1 | grep -i -E "not found|GLdispatch|X11" | head
nvidia-smi -L 2>&1 | head -2
glx=$(find / -xdev -name 'libGLX_nvidia.so.0' 2>/dev/null | head -1)
if [[ -n $glx ]]; then
  printf '{"file_format_version":"1.0.1","ICD":{"library_path":"%s","api_version":"1.4.0"}}\n' "$glx" >/tmp/vkvio_nvidia_icd.json
  cands+=(/tmp/vkvio_nvidia_icd.json)
fi
for f in "${cands[@]}"; do
  echo "== vkvio devices with VK_DRIVER_FILES=$f"
  if VK_DRIVER_FILES=$f VK_LOADER_DEBUG=error,warn,driver LD_LIBRARY_PATH="$dev/lib" timeout 30 "$dev/bin/vkvio" devices 2>&1 | tail -25 | tee /tmp/vkvio_devices.txt \
     && grep -qi nvidia /tmp/vkvio_devices.txt; then
    echo "$f" >"$O/vk_driver_files.txt"; echo "usable: $f"; break
  fi
done
