# SPDX-License-Identifier: BSD-3-Clause
"""vkvio.batch on a local Dask cluster of 2 worker processes: the table equals `vkvio bench`'s,
a rerun skips finished cells, failures are reported with the rest kept, a dying worker's cell is
retried once, and an unreachable scheduler is a quick clear error (also from `vkvio bench --dask`)."""
import json
import os
import re
import shutil
import socket
import subprocess
import time

import pytest
from conftest import CALIB, run_tool

import vkvio
import vkvio.batch

distributed = pytest.importorskip("distributed", reason="python3-distributed is not installed")
MAX_FRAMES = 15


def app():
    path = os.environ.get("VKVIO_APP")
    if not path:
        pytest.fail("VKVIO_APP must name the vkvio binary (ctest sets it)")
    return path


@pytest.fixture(scope="module")
def sequences(synthetic, tmp_path_factory):
    root = tmp_path_factory.mktemp("batch")
    paths = {}
    for name in ("seqA", "seqB", "doomed"):
        paths[name] = root / name
        shutil.copytree(synthetic, paths[name])
    return paths


@pytest.fixture(scope="module")
def client():
    # The worker processes inherit this: a worker starting the cell "doomed_cpu" dies.
    os.environ[vkvio.batch.KILL_WORKER_ENV] = "doomed_cpu"
    try:
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                           resources={"GPU": 1})
        c = distributed.Client(cluster)
    finally:
        del os.environ[vkvio.batch.KILL_WORKER_ENV]
    yield c
    c.close()
    cluster.close()


def rows_without_timing(out):
    """bench.json's rows with what differs from run to run (times, speed-ups) left out."""
    rows = json.load(open(os.path.join(out, "bench.json")))["rows"]
    for row in rows:
        for key in ("timing_ms", "fps", "wall_time_s", "fe_speedup", "e2e_speedup"):
            row.pop(key)
    return rows


def table_columns(out):
    """table.txt's sequence, frontend, preset, ATE and RTE columns (cells are 2+ spaces apart)."""
    lines = open(os.path.join(out, "table.txt")).read().splitlines()
    rows = [re.split(r"\s{2,}", line.strip()) for line in lines]
    assert all(len(r) == 12 for r in rows), rows
    return [r[:3] + r[-2:] for r in rows]


def test_the_table_equals_the_serial_bench_and_a_rerun_skips_finished_cells(sequences, client, tmp_path):
    serial = tmp_path / "serial"
    run_tool(app(), "bench", sequences["seqA"], sequences["seqB"], "--calib", CALIB, "--frontends", "cpu", "--lite",
             "--max-frames", MAX_FRAMES, "--out", serial)
    out = tmp_path / "dask"
    seen = []
    result = vkvio.batch.run([sequences["seqA"], sequences["seqB"]], [CALIB], out, configs=["default", "lite"],
                             frontends=["cpu"], max_frames=MAX_FRAMES, scheduler=client,
                             progress=lambda done, total, o: seen.append((done, total, o.cell.name, o.status)))
    assert [o.status for o in result.outcomes] == ["done"] * 4 and result.failed == []
    assert [s[:2] for s in seen] == [(1, 4), (2, 4), (3, 4), (4, 4)]
    assert sorted(s[2] for s in seen) == ["seqA_cpu", "seqA_cpu_lite", "seqB_cpu", "seqB_cpu_lite"]
    assert {o.host for o in result.outcomes} == {socket.gethostname()}
    serial_rows = rows_without_timing(serial)
    assert [r["preset"] for r in serial_rows] == ["default", "lite"] * 2 and serial_rows[0]["extra"]["poses"] > 5
    assert rows_without_timing(out) == serial_rows
    assert table_columns(out) == table_columns(serial)
    for name in ("table.txt", "cameras.txt", "failed.txt"):
        assert (out / name).exists()
    assert (out / "failed.txt").read_text() == ""
    assert sorted(os.listdir(out / "seqA_cpu")) == sorted(os.listdir(serial / "seqA_cpu") + ["cell.json"])

    before = (out / "bench.json").read_text()
    again = vkvio.batch.run([sequences["seqA"], sequences["seqB"]], [CALIB], out, configs=["default", "lite"],
                            frontends=["cpu"], max_frames=MAX_FRAMES, scheduler=client)
    assert [o.status for o in again.outcomes] == ["skipped"] * 4
    assert (out / "bench.json").read_text() == before
    # Other parameters are another run: not skipped.
    other = vkvio.batch.run([sequences["seqA"]], [CALIB], out, frontends=["cpu"], max_frames=MAX_FRAMES - 5,
                            scheduler=client)
    assert [o.status for o in other.outcomes] == ["done"]


def test_failed_cells_are_reported_and_the_rest_kept(sequences, client, tmp_path):
    missing = tmp_path / "not_on_the_worker"
    out = tmp_path / "out"
    start = time.monotonic()
    result = vkvio.batch.run([sequences["seqA"], missing, sequences["doomed"]], [CALIB], out, frontends=["cpu"],
                             max_frames=MAX_FRAMES, scheduler=client)
    assert time.monotonic() - start < 120
    status = {o.cell.name: o for o in result.outcomes}
    assert status["seqA_cpu"].status == "done"
    lost = status["not_on_the_worker_cpu"]
    assert lost.status == "failed"
    assert lost.error == f"host {socket.gethostname()}: sequence path {missing} does not exist on this worker"
    doomed = status["doomed_cpu"]
    assert doomed.status == "failed" and doomed.attempts == 2
    assert doomed.error == "the worker running it died 2 times (the cell was retried once)"
    failed = (out / "failed.txt").read_text().splitlines()
    assert failed == [f"failed: not_on_the_worker_cpu: {lost.error}", f"failed: doomed_cpu: {doomed.error}"]
    assert [r["dataset"] for r in rows_without_timing(out)] == ["seqA"]
    assert not (out / "doomed_cpu").exists() and not [n for n in os.listdir(out) if n.startswith(".")]


def test_an_unreachable_scheduler_is_a_quick_clear_error(sequences, tmp_path):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    start = time.monotonic()
    with pytest.raises(vkvio.BatchError, match=f"cannot reach the Dask scheduler at {address} within 2 s"):
        vkvio.batch.run([sequences["seqA"]], [CALIB], tmp_path / "a", frontends=["cpu"], scheduler=address,
                        connect_timeout_s=2)
    assert time.monotonic() - start < 10
    # A scheduler without workers: an error, not tasks waiting for ever.
    empty = distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=":0")
    try:
        with pytest.raises(vkvio.BatchError, match=f"the Dask scheduler at {empty.scheduler_address} has no worker"):
            vkvio.batch.run([sequences["seqA"]], [CALIB], tmp_path / "c", frontends=["cpu"],
                            scheduler=empty.scheduler_address, connect_timeout_s=2)
    finally:
        empty.close()
    with pytest.raises(vkvio.BatchError, match="n_workers 0: expected an integer >= 1"):
        vkvio.batch.run([sequences["seqA"]], [CALIB], tmp_path / "d", frontends=["cpu"], n_workers=0)
    # The same through the command line: vkvio bench --dask hands the grid to vkvio.batch.
    env = dict(os.environ)
    start = time.monotonic()
    result = subprocess.run([app(), "bench", str(sequences["seqA"]), "--calib", CALIB, "--frontends", "cpu",
                             "--out", str(tmp_path / "b"), "--dask", address], capture_output=True, text=True,
                            timeout=60, env=env)
    assert time.monotonic() - start < 20
    assert result.returncode == 1
    assert f"error: cannot reach the Dask scheduler at {address} within 5 s" in result.stderr


def test_the_grid_is_checked_before_anything_runs(sequences, tmp_path):
    with pytest.raises(vkvio.BatchError, match="one calibration for all datasets or one per dataset"):
        vkvio.batch.make_grid([sequences["seqA"], sequences["seqB"], sequences["doomed"]], [CALIB, CALIB])
    with pytest.raises(vkvio.BatchError, match="two cells would write the same run directory"):
        vkvio.batch.make_grid([sequences["seqA"], tmp_path / "x" / "seqA"], [CALIB])
    with pytest.raises(vkvio.BatchError, match="nope.json: no such file"):
        vkvio.batch.make_grid([sequences["seqA"]], [CALIB], configs=[str(tmp_path / "nope.json")])
    cells = vkvio.batch.make_grid([sequences["seqA"]], [CALIB], configs=["default", "lite"], frontends=["cpu", "vulkan"])
    assert [c.name for c in cells] == ["seqA_cpu", "seqA_vulkan", "seqA_cpu_lite", "seqA_vulkan_lite"]
    assert [c.uses_gpu for c in cells] == [False, True, False, True]
