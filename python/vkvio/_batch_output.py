# SPDX-License-Identifier: BSD-3-Clause
"""vkvio.batch on the client: the output folder, one run directory per cell written whole, and the table."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from typing import Dict, List

from ._batch_grid import Cell
from .errors import BatchError


def is_finished(cell: Cell, out: str) -> bool:
    """Whether an earlier run left this cell's run directory whole, with the same parameters."""
    folder = os.path.join(out, cell.name)
    try:
        with open(os.path.join(folder, "cell.json")) as f:
            same = json.load(f) == json.loads(json.dumps(cell.fingerprint()))
    except (OSError, ValueError):
        return False
    return same and os.path.isfile(os.path.join(folder, "summary.json"))


def as_bench_summary(text: bytes, cell: Cell) -> bytes:
    """summary.json of `vkvio run` as `vkvio bench` writes it: the config label as the preset
    (so that speed-ups pair each run with the CPU run of the same config) and bench's extra keys."""
    summary = json.loads(text)
    summary["preset"] = cell.config.label
    extra = summary.get("extra")
    if isinstance(extra, dict):
        extra.pop("calibration", None)
        extra["config"] = cell.config.path or ""
        extra["threaded"] = cell.threaded
        extra["prediction_wait"] = False  # a cell never runs `vkvio run --prediction-wait`
    return (json.dumps(summary, indent=2) + "\n").encode()


def write_run_directory(cell: Cell, files: Dict[str, bytes], out: str) -> None:
    """The cell's files under out/NAME, all or nothing: written beside it, then renamed into place."""
    final = os.path.join(out, cell.name)
    staging = tempfile.mkdtemp(prefix=f".{cell.name}.", dir=out)
    try:
        for rel, data in files.items():
            if rel == "summary.json":
                data = as_bench_summary(data, cell)
            path = os.path.join(staging, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "wb") as f:
                f.write(data)
        with open(os.path.join(staging, "cell.json"), "w") as f:
            json.dump(cell.fingerprint(), f, indent=2)
        if os.path.exists(final):
            shutil.rmtree(final)
        os.rename(staging, final)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def make_table(app: str, run_dirs: List[str], out: str) -> str:
    """bench.json, table.txt and cameras.txt of the finished run directories (`vkvio table`); the table."""
    proc = subprocess.run([app, "table", *run_dirs, "--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True)
    if proc.returncode != 0:
        raise BatchError(f"vkvio table failed: {proc.stderr.strip()}")
    return proc.stdout
