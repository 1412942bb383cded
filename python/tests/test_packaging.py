# SPDX-License-Identifier: BSD-3-Clause
"""`pip install --target DIR .` and `pip install .` (into a venv) with pip's build isolation and no package index: the in-tree
backend finds Debian's setuptools, setup.py reuses the configured build (VKVIO_BUILD_DIR, nothing
rebuilt), and the installed package imports in a clean interpreter and runs a short sequence."""
import os
import subprocess
import sys

import pytest
from conftest import CALIB, SOURCE_DIR


def test_pip_install_target_gives_a_package_that_runs(synthetic, tmp_path):
    build_dir = os.environ.get("VKVIO_BUILD_DIR")
    if not build_dir:
        pytest.fail("VKVIO_BUILD_DIR must name the configured build folder (ctest sets it)")
    target = tmp_path / "site"
    env = dict(os.environ, VKVIO_BUILD_DIR=build_dir, VKVIO_SETUPTOOLS_DIR=str(tmp_path / "setuptools"),
               PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1", VKVIO_BUILD_JOBS="1")
    env.pop("PYTHONPATH", None)
    result = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--target", str(target), SOURCE_DIR],
                            capture_output=True, text=True, timeout=600, env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-4000:]
    package = target / "vkvio"
    for name in ("__init__.py", "batch.py", "_vkvio.pyi", "py.typed", "bin/vkvio", "data/config/euroc.json"):
        assert (package / name).exists(), name
    assert os.access(package / "bin" / "vkvio", os.X_OK)
    assert [p for p in os.listdir(package) if p.startswith("_vkvio.") and p.endswith(".so")]

    # Every shared library resolves outside the build tree: the same holds on a clean machine
    # with the Debian packages of scripts/packages.txt.
    for binary in [package / "bin" / "vkvio"] + list(package.glob("_vkvio*.so")):
        ldd = subprocess.run(["ldd", str(binary)], capture_output=True, text=True, check=True).stdout
        assert "not found" not in ldd and build_dir not in ldd, ldd

    # A clean interpreter: -I ignores PYTHONPATH and the user's site; only the target is added.
    script = f"""
import sys
sys.path.insert(0, {str(target)!r})
import vkvio
assert vkvio.__file__.startswith({str(target)!r}), vkvio.__file__
ds = vkvio.open_dataset({str(synthetic)!r})
results = vkvio.run(ds, vkvio.Odometry(vkvio.Calibration.load({CALIB!r}), sync=True), max_frames=10)
print(len(results), sum(r.pose is not None for r in results))
"""
    clean = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VKVIO_APP")}
    result = subprocess.run([sys.executable, "-I", "-c", script], capture_output=True, text=True, timeout=300,
                            env=clean, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    n, posed = map(int, result.stdout.split())
    assert n == 10 and posed > 3
    version = subprocess.run([str(package / "bin" / "vkvio"), "--version"], capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout.strip()

    # `pip install .` into an interpreter's own site-packages: a venv that sees Debian's numpy (the
    # system interpreter with --break-system-packages is the same install). Debian's pip drives it
    # from outside (--python), so the venv needs no pip of its own (python3-venv's ensurepip).
    venv = tmp_path / "env"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", "--system-site-packages", str(venv)], check=True)
    result = subprocess.run([sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install",
                             "--no-deps", SOURCE_DIR], capture_output=True, text=True, timeout=600, env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-4000:]
    result = subprocess.run([str(venv / "bin" / "python"), "-I", "-c", "import vkvio, vkvio.batch; print(vkvio.__file__)"],
                            capture_output=True, text=True, timeout=120, env=clean, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith(str(venv / "lib")) and "site-packages/vkvio/" in result.stdout
