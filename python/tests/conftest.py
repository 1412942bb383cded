# SPDX-License-Identifier: BSD-3-Clause
"""Fixtures of the Python package tests: a synthetic ASL sequence and the calibration it fits."""
import os
import subprocess
import sys

import pytest

SOURCE_DIR = os.environ.get("VKVIO_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BAG_TOOLS = os.path.join(SOURCE_DIR, "tests", "bags")
CALIB = os.path.join(BAG_TOOLS, "synthetic_calib.json")  # the rig make_synthetic_asl.py renders


def run_tool(*args, timeout=300):
    result = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=timeout)
    assert result.returncode == 0, f"{args}: {result.stdout}\n{result.stderr}"
    return result


@pytest.fixture(scope="session")
def synthetic(tmp_path_factory):
    root = tmp_path_factory.mktemp("synthetic")
    run_tool(sys.executable, os.path.join(BAG_TOOLS, "make_synthetic_asl.py"), root, "--frames", "30")
    return root


@pytest.fixture(scope="session")
def calib():
    import vkvio
    return vkvio.Calibration.load(CALIB)
