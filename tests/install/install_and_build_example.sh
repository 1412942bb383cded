#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the built library into a fresh prefix, builds examples/cpp against that prefix alone,
# and runs it on a small synthetic sequence: the installed package is complete and usable.
# With WITH_PYTHON=ON it also installs the Python package there and imports it from the prefix.
#   install_and_build_example.sh BUILD_DIR SOURCE_DIR PYTHON WORK_DIR WITH_PYTHON
set -euo pipefail
build=$1 src=$2 python=$3 work=$4 with_python=${5:-OFF}
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" --component dev > "$work/install.log"
test -f "$work/prefix/lib/cmake/vkvio/vkvioConfig.cmake"
test -f "$work/prefix/include/vkvio/odometry/odometry.hpp"
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src/examples/cpp" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" \
  "${launcher[@]}" > "$work/configure.log"
# The example must see the installed headers, never the source tree.
if grep -q "$src/src" "$work/build/CMakeFiles/live_odometry.dir/flags.make"; then
  echo "FAIL: the example compiles against $src/src instead of the install prefix"
  exit 1
fi
cmake --build "$work/build" > "$work/build.log"
"$python" "$src/tests/bags/make_synthetic_asl.py" "$work/data" --frames 12
"$work/build/live_odometry" "$work/data" "$src/tests/bags/synthetic_calib.json" | tee "$work/run.log"
grep -q "^12 frames, 12 poses$" "$work/run.log"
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
echo "installed package: example built and ran"
