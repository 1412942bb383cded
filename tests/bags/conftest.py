# SPDX-License-Identifier: BSD-3-Clause
"""Fixtures of the bag tests: the vkvio app, a synthetic ASL sequence and bags made from it."""
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("VKVIO_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
CALIB = os.path.join(HERE, "synthetic_calib.json")  # the rig make_synthetic_asl.py renders
EUROC_CALIB = os.path.join(SOURCE_DIR, "data", "calib", "basalt_euroc_ds_calib.json")


def run_tool(*args, check=True, timeout=300):
    result = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=timeout)
    if check and result.returncode != 0:
        raise AssertionError(f"{args} failed ({result.returncode}):\n{result.stdout}\n{result.stderr}")
    return result


@pytest.fixture(scope="session")
def app():
    path = os.environ.get("VKVIO_APP")
    if not path or not os.path.exists(path):
        pytest.fail("VKVIO_APP must name the built vkvio binary (ctest sets it)")
    return path


def make_bags(asl, *args, ros1=None, ros2=None):
    cmd = [sys.executable, os.path.join(HERE, "make_bags.py"), asl]
    if ros1:
        cmd += ["--ros1", ros1]
    if ros2:
        cmd += ["--ros2", ros2]
    run_tool(*cmd, *args)


@pytest.fixture(scope="session")
def synthetic(tmp_path_factory):
    root = tmp_path_factory.mktemp("synthetic")
    run_tool(sys.executable, os.path.join(HERE, "make_synthetic_asl.py"), root, "--frames", "30")
    return root


@pytest.fixture(scope="session")
def synthetic_ros1(synthetic, tmp_path_factory):
    bag = tmp_path_factory.mktemp("ros1") / "rec.bag"
    make_bags(synthetic, ros1=bag)
    return bag
