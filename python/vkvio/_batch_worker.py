# SPDX-License-Identifier: BSD-3-Clause
"""vkvio.batch on a Dask worker: one cell run as a ``vkvio run`` process, its run directory returned."""
from __future__ import annotations

import importlib
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from typing import Any, Dict, List, Optional

from ._batch_grid import Cell
from .errors import BatchError

#: A test hook: a worker whose environment names a cell here exits (dies) when it starts that cell.
KILL_WORKER_ENV = "VKVIO_BATCH_TEST_KILL_WORKER"


def find_app() -> str:
    """The vkvio program: $VKVIO_APP, else the one installed with this package, else PATH's."""
    candidates = [os.environ.get("VKVIO_APP", ""), os.path.join(os.path.dirname(os.path.abspath(__file__)), "bin", "vkvio"),
                  shutil.which("vkvio") or ""]
    for app in candidates:
        if app and os.path.isfile(app) and os.access(app, os.X_OK):
            return app
    raise BatchError(f"host {socket.gethostname()}: no vkvio program (set VKVIO_APP, install the package with pip, "
                     "or put vkvio on PATH)")


def distributed_module() -> Any:
    """Dask distributed, imported when first needed (typed Any: it has no complete annotations)."""
    try:
        return importlib.import_module("distributed")
    except ImportError:
        raise BatchError("vkvio.batch needs Dask distributed (Debian: apt-get install python3-distributed)") from None


def _attempt(counter: Optional[str]) -> int:
    """This start's number (1, 2, ...), counted on the scheduler so that a worker's death is seen."""
    if counter is None:
        return 1
    variable = distributed_module().Variable(counter)
    try:
        previous = int(variable.get(timeout=10))  # the client set it to 0 before submitting
    except Exception as error:  # a scheduler that lost it: count this start as the first
        print(f"warning: {counter}: no attempt count on the scheduler ({error}); counted as the first",
              file=sys.stderr)
        previous = 0
    variable.set(previous + 1)
    return previous + 1


def _command(cell: Cell, app: str, out: str) -> List[str]:
    cmd = [app, "run", cell.dataset, "--calib", cell.calib, "--frontend", cell.frontend,
           "--preset", "lite" if cell.config.lite else "default", "--allow-degraded", "--out", out]
    if cell.config.path:
        cmd += ["--config", cell.config.path]
    if not cell.threaded:
        cmd.append("--sync")  # vkvio bench's default: one frame after the other, E2E = FE + BE
    if cell.max_frames > 0:
        cmd += ["--max-frames", str(cell.max_frames)]
    device = cell.device or os.environ.get("VKVIO_DEVICE", "")
    if cell.uses_gpu and device:
        cmd += ["--device", device]
    if cell.force:
        cmd.append("--force")
    return cmd


def run_cell(cell: Cell, counter: Optional[str] = None, max_attempts: int = 2) -> Dict[str, Any]:
    """Runs one cell in its own process and returns its run directory's files (as bytes).

    Runs on a Dask worker. Never raises for a failing run: it returns {"status": "failed",
    "error": ...} naming the host, so the client reports it and keeps the other cells.
    """
    host = socket.gethostname()
    attempt = _attempt(counter)
    base = {"host": host, "attempts": attempt, "seconds": 0.0}
    if attempt > max_attempts:
        return dict(base, status="failed", attempts=attempt - 1,
                    error=f"the worker running it died {attempt - 1} times (the cell was retried once)")
    if os.environ.get(KILL_WORKER_ENV) == cell.name:
        os._exit(70)  # the test of a worker dying mid-task
    for what, path in (("sequence", cell.dataset), ("calibration", cell.calib), ("config", cell.config.path)):
        if path and not os.path.exists(path):
            return dict(base, status="failed", error=f"host {host}: {what} path {path} does not exist on this worker")
    try:
        app = find_app()
    except BatchError as error:
        return dict(base, status="failed", error=str(error))
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="vkvio_cell_") as tmp:
        run_dir = os.path.join(tmp, cell.name)
        proc = subprocess.run(_command(cell, app, run_dir), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        seconds = time.monotonic() - start
        if proc.returncode != 0:
            lines = [line for line in proc.stderr.splitlines() if line.strip()]
            errors = [line for line in lines if line.startswith("error")]
            why = (errors or lines or [f"exit status {proc.returncode}"])[-1]
            if proc.returncode < 0:
                why = f"killed by signal {-proc.returncode}; {why}"
            return dict(base, status="failed", seconds=seconds, error=f"host {host}: {why}")
        files = {}
        for root, _, names in os.walk(run_dir):
            for name in names:
                path = os.path.join(root, name)
                with open(path, "rb") as f:
                    files[os.path.relpath(path, run_dir)] = f.read()
    return dict(base, status="done", seconds=seconds, files=files)
