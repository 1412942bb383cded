#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the built library into a fresh prefix and checks that the installed package is complete,
# self-contained and no bigger than the API needs:
#  - the public headers (include/vkvio/*.hpp) are there, and nothing test-only, no shader header
#    and no header of the Vulkan frontend's or gpu/'s internals is;
#  - every installed header compiles on its own against the prefix (tests/install/each_header);
#  - examples/cpp, which includes public headers only, builds against that prefix alone and runs on
#    a small synthetic sequence with each frontend of the build (the Vulkan one on lavapipe).
# With WITH_PYTHON=ON it also installs the Python package there and imports it from the prefix.
#   install_and_build_example.sh BUILD_DIR SOURCE_DIR PYTHON WORK_DIR WITH_PYTHON FRONTENDS
set -euo pipefail
build=$1 src=$2 python=$3 work=$4 with_python=${5:-OFF} frontends=${6:-cpu}
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" --component dev > "$work/install.log"
test -f "$work/prefix/lib/cmake/vkvio/vkvioConfig.cmake"
include="$work/prefix/include"

fail() { echo "FAIL: $*"; exit 1; }
for header in "$src"/include/vkvio/*.hpp; do
  test -f "$include/vkvio/$(basename "$header")" || fail "public header vkvio/$(basename "$header") is not installed"
done
leaked=$(cd "$include" && find . -type f \( -name '*_test*' -o -name '*test_support*' -o -name '*test_fixtures*' \
  -o -path '*/shaders/*' -o -path './vkvio/gpu/*' -o -path './vkvio/frontend/vulkan/*' -o -path './vkvio/frontend/cpu/*' \
  -o -path './vkvio/pipeline/*' -o -path './vkvio/sim/*' \) | sort)
[ -z "$leaked" ] || fail "internal headers installed: $leaked"
if grep -rlE '^\s*#\s*include\s*[<"](gtest|gmock|opencv2|pybind11|vulkan|CLI)/' "$include"; then
  fail "an installed header includes a test-only, binding or Vulkan header (above)"
fi
echo "installed: $(find "$include" -name '*.hpp' | wc -l) headers ($(ls "$src"/include/vkvio/*.hpp | wc -l) public)"

launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src/tests/install/each_header" -B "$work/each_header" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" "${launcher[@]}" > "$work/each_header_configure.log"
cmake --build "$work/each_header" -j2 > "$work/each_header_build.log" 2>&1 || {
  tail -40 "$work/each_header_build.log"; fail "an installed header does not compile on its own (above)"; }
echo "every installed header compiles on its own"

# The example is the documented way in: it may use the public headers only.
if grep -nE '^\s*#\s*include\s*"vkvio/[^"]+/' "$src"/examples/cpp/*.cpp; then
  fail "examples/cpp includes a header that is not public (above)"
fi
cmake -S "$src/examples/cpp" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" \
  "${launcher[@]}" > "$work/configure.log"
# The example must see the installed headers, never the source tree.
if grep -q "$src/src\|$src/include" "$work/build/CMakeFiles/live_odometry.dir/flags.make"; then
  fail "the example compiles against $src instead of the install prefix"
fi
cmake --build "$work/build" > "$work/build.log"
"$python" "$src/tests/bags/make_synthetic_asl.py" "$work/data" --frames 12
for frontend in $frontends; do
  "$work/build/live_odometry" --frontend "$frontend" "$work/data" "$src/tests/bags/synthetic_calib.json" \
    | tee "$work/run_$frontend.log"
  grep -q "^12 frames, 12 poses$" "$work/run_$frontend.log" || fail "the example with the $frontend frontend"
done
# The runtime component: the app with the data files a user needs (configs, calibrations, scenes,
# the report script), found from the prefix, not from this source tree (issue 24).
cmake --install "$build" --prefix "$work/prefix" --component runtime > "$work/install_runtime.log"
test -f "$work/prefix/share/vkvio/data/calib/basalt_euroc_ds_calib.json"
test -f "$work/prefix/share/vkvio/data/config/euroc.json"
test -f "$work/prefix/share/vkvio/data/scenes/room.json"
test -f "$work/prefix/share/vkvio/tools/plot_report.py"
if "$work/prefix/bin/vkvio" simulate "$work/sim" --calib no_such_rig > "$work/sim.log" 2>&1; then
  echo "FAIL: simulate with an unknown rig name succeeded"
  exit 1
fi
if ! grep -q "in $work/prefix/share/vkvio/data/calib" "$work/sim.log"; then
  echo "FAIL: the installed app does not look for its data in the prefix:"
  cat "$work/sim.log"
  exit 1
fi
if [ "$with_python" = ON ]; then
  cmake --install "$build" --prefix "$work/prefix" --component python > "$work/install_python.log"
  (cd "$work" && PYTHONPATH="$work/prefix/lib/python3/dist-packages" "$python" -c \
    "import vkvio, sys; assert vkvio.__file__.startswith('$work/prefix'), vkvio.__file__; print('python package:', vkvio.__file__)")
fi
echo "installed package: every header compiles alone; the example built and ran with: $frontends"
