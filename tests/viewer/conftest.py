# SPDX-License-Identifier: BSD-3-Clause
"""Fixtures of the viewer tests: the vkvio app and a live `vkvio run --view` on the repository's
12 real EuRoC frames (the client that speaks to it: viewer_client.py)."""
import os

import pytest

from viewer_client import Cdr, FoxgloveClient, SUBPROTOCOL, Viewer, read_trajectory_csv  # noqa: F401 (used by tests)

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("VKVIO_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
EUROC = os.path.join(SOURCE_DIR, "data", "euroc_v101_frames")
EUROC_CALIB = os.path.join(SOURCE_DIR, "data", "calib", "basalt_euroc_ds_calib.json")


@pytest.fixture(scope="session")
def app():
    path = os.environ.get("VKVIO_APP", "")
    assert os.path.isfile(path), "VKVIO_APP must name the built vkvio binary (ctest sets it)"
    return path


def run_with_view(app, out, *extra):
    return Viewer([app, "run", EUROC, "--calib", EUROC_CALIB, "--out", out, "--view", "0", *extra])
