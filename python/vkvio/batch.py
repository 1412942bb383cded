# SPDX-License-Identifier: BSD-3-Clause
"""Evaluation at scale: a grid of (sequence x config x frontend) run as Dask tasks.

Each cell of the grid is one Dask task, and each task one process: ``vkvio run`` on one sequence
with one config and frontend, on whichever worker the scheduler picks (a GPU cell only on a worker
that offers the ``GPU`` resource). The run directory comes back to the client, so the workers need
the sequences and the ``vkvio`` program but no shared output folder. The client writes one run
directory per cell under ``out`` and then, with ``vkvio table``, the same bench.json, table.txt
and cameras.txt as ``vkvio bench`` (plus failed.txt). A failed cell is reported and the others are
kept; a rerun into the same ``out`` skips the cells already finished with the same parameters; a
worker that dies while running a cell has it retried once, then it is reported failed.

    import vkvio.batch
    result = vkvio.batch.run(["/data/MH_01", "/data/V1_01"], calibs=["euroc_calib.json"],
                             out="bench_out", frontends=["cpu", "vulkan"], configs=["default", "lite"],
                             scheduler="tcp://head-node:8786")
    print(result.table)

From the shell: ``python3 -m vkvio.batch --scheduler ADDRESS DATASET... --calib C --out DIR`` or
``vkvio bench DATASET... --calib C --out DIR --dask ADDRESS``. Guide: docs/scale.md.
"""
from __future__ import annotations

import argparse
import importlib
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import uuid
from dataclasses import asdict, dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

from .errors import BatchError

__all__ = ["ConfigSpec", "Cell", "CellOutcome", "BatchResult", "parse_config", "make_grid", "run", "main"]

PathLike = Union[str, "os.PathLike[str]"]

#: A test hook: a worker whose environment names a cell here exits (dies) when it starts that cell.
KILL_WORKER_ENV = "VKVIO_BATCH_TEST_KILL_WORKER"


@dataclass(frozen=True)
class ConfigSpec:
    """One entry of the grid's config axis.

    Attributes
    ----------
    label : str
        The "Preset" column of the table ("default", "lite", or the config file's name).
    path : str or None
        Basalt config JSON, or None for the built-in defaults.
    lite : bool
        Whether the lite preset is applied on top.
    """

    label: str
    path: Optional[str] = None
    lite: bool = False


def parse_config(spec: Union[str, ConfigSpec]) -> ConfigSpec:
    """A config entry from its text: "default", "lite", "PATH" or "PATH+lite" (the label is then
    the file's name without .json, with "+lite")."""
    if isinstance(spec, ConfigSpec):
        return spec
    if not isinstance(spec, str) or not spec:
        raise BatchError(f"config {spec!r}: expected 'default', 'lite', a config JSON path or 'PATH+lite'")
    if spec in ("default", "lite"):
        return ConfigSpec(spec, None, spec == "lite")
    lite = spec.endswith("+lite")
    path = os.path.abspath(spec[:-5] if lite else spec)
    if not os.path.isfile(path):
        raise BatchError(f"config {path}: no such file")
    stem = os.path.splitext(os.path.basename(path))[0]
    return ConfigSpec(stem + ("+lite" if lite else ""), path, lite)


def dataset_name(path: str) -> str:
    """The table's sequence name of a dataset path, as ``vkvio bench`` names it."""
    p = os.path.normpath(path)
    return os.path.basename(p) or os.path.basename(os.path.dirname(p))


@dataclass(frozen=True)
class Cell:
    """One run of the grid: a sequence with one config and one frontend.

    Attributes
    ----------
    dataset, calib : str
        Absolute paths, as the client sees them (the workers must see the same).
    config : ConfigSpec
    frontend : str
        "cpu" or "vulkan".
    max_frames : int
        At most this many frames (0: all).
    threaded : bool
        Frontend and backend on their own threads (``vkvio bench --threaded``); else one after the
        other per frame, deterministic.
    device : str
        Vulkan device for GPU cells ('' : the worker's VKVIO_DEVICE, else the best one).
    force : bool
        Run despite input checks that would refuse (``--force``).
    """

    dataset: str
    calib: str
    config: ConfigSpec
    frontend: str
    max_frames: int = 0
    threaded: bool = False
    device: str = ""
    force: bool = False

    @property
    def name(self) -> str:
        """The run directory's name: SEQUENCE_FRONTEND, with the config label unless "default"."""
        base = f"{dataset_name(self.dataset)}_{self.frontend}"
        if self.config.label == "default":
            return base
        if self.config.label == "lite":
            return base + "_lite"
        return f"{base}_{self.config.label.replace('+', '_')}"

    @property
    def uses_gpu(self) -> bool:
        """Whether the cell needs a worker with the GPU resource."""
        return self.frontend != "cpu"

    def fingerprint(self) -> Dict[str, Any]:
        """What makes two cells the same run (a rerun skips a finished cell with the same one)."""
        return asdict(self)


@dataclass
class CellOutcome:
    """What became of one cell.

    Attributes
    ----------
    cell : Cell
    status : str
        "done" (ran now), "skipped" (finished by an earlier run) or "failed".
    host : str
        The worker's host name ('' when skipped).
    seconds : float
        Wall-clock time of the cell's process on the worker.
    error : str
        Why it failed ('' otherwise).
    attempts : int
        How many times a worker started it.
    """

    cell: Cell
    status: str
    host: str = ""
    seconds: float = 0.0
    error: str = ""
    attempts: int = 0


@dataclass
class BatchResult:
    """The outcome of :func:`run`.

    Attributes
    ----------
    out : str
        The output folder (run directories, bench.json, table.txt, cameras.txt, failed.txt).
    outcomes : list of CellOutcome
        One per cell, in grid order.
    table : str
        The runtime table as ``vkvio bench`` prints it ('' when no cell finished).
    wall_time_s : float
        Wall-clock time of the whole batch.
    """

    out: str
    outcomes: List[CellOutcome] = field(default_factory=list)
    table: str = ""
    wall_time_s: float = 0.0

    @property
    def failed(self) -> List[CellOutcome]:
        """The cells that failed."""
        return [o for o in self.outcomes if o.status == "failed"]

    def __repr__(self) -> str:
        counts = {s: sum(o.status == s for o in self.outcomes) for s in ("done", "skipped", "failed")}
        return (f"<vkvio.batch.BatchResult {len(self.outcomes)} cells: {counts['done']} done, {counts['skipped']} "
                f"skipped, {counts['failed']} failed, {self.wall_time_s:.1f} s, out={self.out!r}>")


def make_grid(datasets: Sequence[PathLike], calibs: Sequence[PathLike], configs: Sequence[Union[str, ConfigSpec]] = ("default",),
              frontends: Sequence[str] = ("cpu", "vulkan"), max_frames: int = 0, threaded: bool = False,
              device: str = "", force: bool = False) -> List[Cell]:
    """The cells of a grid, sequence-major then config then frontend (``vkvio bench``'s order).

    ``calibs`` holds one calibration for all datasets or one per dataset. Paths are made absolute.
    """
    if not datasets:
        raise BatchError("no dataset given")
    if len(calibs) not in (1, len(datasets)):
        raise BatchError(f"calibs: give one calibration for all datasets or one per dataset ({len(datasets)} datasets, "
                         f"{len(calibs)} calibrations)")
    if not frontends:
        raise BatchError("no frontend given")
    if isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 0:
        raise BatchError(f"max_frames {max_frames!r}: expected an integer >= 0 (0: all frames)")
    specs = [parse_config(c) for c in configs]
    labels = [s.label for s in specs]
    if len(set(labels)) != len(labels):
        raise BatchError(f"configs: two entries have the same label ({labels}); rename a config file")
    cells = []
    for d, dataset in enumerate(datasets):
        calib = calibs[0] if len(calibs) == 1 else calibs[d]
        for spec in specs:
            for frontend in frontends:
                cells.append(Cell(os.path.abspath(os.fspath(dataset)), os.path.abspath(os.fspath(calib)), spec, frontend,
                                  max_frames, threaded, device, force))
    names = [c.name for c in cells]
    if len(set(names)) != len(names):
        raise BatchError("two cells would write the same run directory (two datasets with the same folder name?): "
                         + ", ".join(sorted({n for n in names if names.count(n) > 1})))
    return cells


# ----------------------------------------------------------------------------------------------
# On the worker


def find_app() -> str:
    """The vkvio program: $VKVIO_APP, else the one installed with this package, else PATH's."""
    candidates = [os.environ.get("VKVIO_APP", ""), os.path.join(os.path.dirname(os.path.abspath(__file__)), "bin", "vkvio"),
                  shutil.which("vkvio") or ""]
    for app in candidates:
        if app and os.path.isfile(app) and os.access(app, os.X_OK):
            return app
    raise BatchError(f"host {socket.gethostname()}: no vkvio program (set VKVIO_APP, install the package with pip, "
                     "or put vkvio on PATH)")


def _distributed() -> Any:
    """Dask distributed, imported when first needed (typed Any: it has no complete annotations)."""
    try:
        return importlib.import_module("distributed")
    except ImportError:
        raise BatchError("vkvio.batch needs Dask distributed (Debian: apt-get install python3-distributed)") from None


def _attempt(counter: Optional[str]) -> int:
    """This start's number (1, 2, ...), counted on the scheduler so that a worker's death is seen."""
    if counter is None:
        return 1
    variable = _distributed().Variable(counter)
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


# ----------------------------------------------------------------------------------------------
# On the client


def _finished(cell: Cell, out: str) -> bool:
    folder = os.path.join(out, cell.name)
    try:
        with open(os.path.join(folder, "cell.json")) as f:
            same = json.load(f) == json.loads(json.dumps(cell.fingerprint()))
    except (OSError, ValueError):
        return False
    return same and os.path.isfile(os.path.join(folder, "summary.json"))


def _as_bench_summary(text: bytes, cell: Cell) -> bytes:
    """summary.json of `vkvio run` as `vkvio bench` writes it: the config label as the preset
    (so that speed-ups pair each run with the CPU run of the same config) and bench's extra keys."""
    summary = json.loads(text)
    summary["preset"] = cell.config.label
    extra = summary.get("extra")
    if isinstance(extra, dict):
        extra.pop("calibration", None)
        extra["config"] = cell.config.path or ""
        extra["threaded"] = cell.threaded
    return (json.dumps(summary, indent=2) + "\n").encode()


def _write_run_directory(cell: Cell, files: Dict[str, bytes], out: str) -> None:
    """The cell's files under out/NAME, all or nothing: written beside it, then renamed into place."""
    final = os.path.join(out, cell.name)
    staging = tempfile.mkdtemp(prefix=f".{cell.name}.", dir=out)
    try:
        for rel, data in files.items():
            if rel == "summary.json":
                data = _as_bench_summary(data, cell)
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


def _connect(scheduler: Any, n_workers: int, timeout_s: float) -> Any:
    """(client, cluster or None) for a scheduler address, a Client, or None (a local cluster)."""
    dist = _distributed()
    Client, LocalCluster = dist.Client, dist.LocalCluster
    if scheduler is None:
        if isinstance(n_workers, bool) or not isinstance(n_workers, int) or n_workers < 1:
            raise BatchError(f"n_workers {n_workers!r}: expected an integer >= 1 (the local cluster's worker processes)")
        # One cell at a time per worker process; each may use the GPU (one machine, one GPU).
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                               resources={"GPU": 1})
        return Client(cluster), cluster
    if isinstance(scheduler, Client):
        return scheduler, None
    address = str(scheduler)
    try:
        return Client(address, timeout=timeout_s), None
    except (OSError, TimeoutError) as error:
        raise BatchError(f"cannot reach the Dask scheduler at {address} within {timeout_s:g} s ({error}); is "
                         "dask-scheduler running there, and the port open?") from None


def _table(app: str, run_dirs: List[str], out: str) -> str:
    proc = subprocess.run([app, "table", *run_dirs, "--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True)
    if proc.returncode != 0:
        raise BatchError(f"vkvio table failed: {proc.stderr.strip()}")
    return proc.stdout


def run(datasets: Sequence[PathLike], calibs: Sequence[PathLike], out: PathLike,
        configs: Sequence[Union[str, ConfigSpec]] = ("default",), frontends: Sequence[str] = ("cpu", "vulkan"),
        scheduler: Any = None, max_frames: int = 0, threaded: bool = False, device: str = "", force: bool = False,
        n_workers: int = 2, connect_timeout_s: float = 5.0, gpu_resource: str = "GPU",
        progress: Optional[Callable[[int, int, CellOutcome], Any]] = None) -> BatchResult:
    """Runs a grid of (sequence x config x frontend) as Dask tasks and writes ``vkvio bench``'s outputs.

    Parameters
    ----------
    datasets : sequence of path
        Dataset folders or bags, at the same paths on every worker.
    calibs : sequence of path
        One calibration for all datasets or one per dataset.
    out : path
        Output folder on the client: a run directory per cell, bench.json, table.txt, cameras.txt,
        failed.txt. Cells finished there by an earlier call with the same parameters are skipped.
    configs : sequence of str or ConfigSpec
        "default", "lite", "PATH" (a Basalt config JSON) or "PATH+lite".
    frontends : sequence of str
        "cpu" and/or "vulkan" (CPU baseline first, as in ``vkvio bench``).
    scheduler : str, distributed.Client or None
        A scheduler address ("tcp://host:8786"), a connected Client, or None for a local cluster
        of `n_workers` processes.
    max_frames, threaded, device, force
        As ``vkvio bench``'s --max-frames, --threaded, --device, --force.
    connect_timeout_s : float
        How long to try reaching the scheduler.
    gpu_resource : str
        The worker resource a GPU cell asks for (one unit each); '' for none.
    progress : callable, optional
        Called as ``progress(cells_done, cells_total, outcome)`` as each cell ends.

    Returns
    -------
    BatchResult

    Raises
    ------
    BatchError
        The grid is unusable, the scheduler cannot be reached, or the table cannot be made.
        Failed cells do not raise: they are in ``result.failed`` and failed.txt.
    """
    start = time.monotonic()
    cells = make_grid(datasets, calibs, configs, frontends, max_frames, threaded, device, force)
    out_dir = os.path.abspath(os.fspath(out))
    os.makedirs(out_dir, exist_ok=True)
    app = find_app()
    outcomes: Dict[Cell, CellOutcome] = {}
    todo = []
    for cell in cells:
        if _finished(cell, out_dir):
            outcomes[cell] = CellOutcome(cell, "skipped")
        else:
            todo.append(cell)
    done_count = len(outcomes)

    def report(outcome: CellOutcome) -> None:
        nonlocal done_count
        outcomes[outcome.cell] = outcome
        done_count += 1
        if progress is not None:
            progress(done_count, len(cells), outcome)

    if todo:
        client, cluster = _connect(scheduler, n_workers, connect_timeout_s)
        batch_id = uuid.uuid4().hex[:12]
        try:
            try:  # a scheduler without workers would keep the tasks waiting for ever
                client.wait_for_workers(1, timeout=connect_timeout_s)
            except Exception:
                raise BatchError(f"the Dask scheduler at {client.scheduler.address} has no worker (waited "
                                 f"{connect_timeout_s:g} s): start dask-worker processes for it") from None
            as_completed = _distributed().as_completed
            offered = {k for w in client.scheduler_info()["workers"].values() for k in (w.get("resources") or {})}
            futures = {}
            for cell in todo:
                resources = {gpu_resource: 1} if cell.uses_gpu and gpu_resource else None
                if resources and gpu_resource not in offered:
                    report(CellOutcome(cell, "failed", error=f"no Dask worker offers the resource {gpu_resource} "
                                       f"(start GPU workers with dask-worker ... --resources {gpu_resource}=1)"))
                    continue
                key = f"vkvio-cell-{cell.name}-{batch_id}"
                _distributed().Variable(f"{key}-attempts", client=client).set(0)
                futures[client.submit(run_cell, cell, f"{key}-attempts", key=key, pure=False,
                                      resources=resources)] = cell
            for future in as_completed(list(futures)):
                cell = futures[future]
                try:
                    r = future.result()
                except Exception as error:  # KilledWorker (a scheduler allowing fewer deaths), a lost connection
                    report(CellOutcome(cell, "failed", error=f"{type(error).__name__}: {error}"))
                    continue
                outcome = CellOutcome(cell, r["status"], r["host"], float(r["seconds"]), r.get("error", ""),
                                      int(r["attempts"]))
                if outcome.status == "done":
                    _write_run_directory(cell, r["files"], out_dir)
                report(outcome)
        finally:
            for cell in todo:
                try:
                    _distributed().Variable(f"vkvio-cell-{cell.name}-{batch_id}-attempts", client=client).delete()
                except Exception:  # nothing to delete: the cell never started
                    pass
            if client is not scheduler:  # made here (an address or a local cluster): closed here
                client.close()
            if cluster is not None:
                cluster.close()

    result = BatchResult(out_dir, [outcomes[c] for c in cells])
    finished = [os.path.join(out_dir, o.cell.name) for o in result.outcomes if o.status != "failed"]
    failed_lines = "".join(f"failed: {o.cell.name}: {o.error}\n" for o in result.failed)
    with open(os.path.join(out_dir, "failed.txt.tmp"), "w") as f:
        f.write(failed_lines)
    os.replace(os.path.join(out_dir, "failed.txt.tmp"), os.path.join(out_dir, "failed.txt"))
    if finished:
        result.table = _table(app, finished, out_dir)
    result.wall_time_s = time.monotonic() - start
    return result


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python3 -m vkvio.batch``: ``vkvio bench``'s options plus --scheduler (what ``vkvio bench
    --dask`` calls). Exit status 0 when every cell finished, 1 otherwise."""
    parser = argparse.ArgumentParser(prog="python3 -m vkvio.batch", description=__doc__.split("\n\n")[0])
    parser.add_argument("datasets", nargs="+", metavar="DATASET", help="dataset folders or bags (same paths on every worker)")
    parser.add_argument("--calib", action="append", required=True, help="calibration (one for all, or one per dataset)")
    parser.add_argument("--out", required=True, help="output folder (run directories, bench.json, table.txt)")
    parser.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://head:8786 (default: a local cluster)")
    parser.add_argument("--workers", type=int, default=2, help="workers of the local cluster (without --scheduler)")
    parser.add_argument("--config", help="Basalt config JSON for every run (as vkvio bench)")
    parser.add_argument("--lite", action="store_true", help="also every frontend with the lite preset")
    parser.add_argument("--configs", help="comma-separated config axis instead: default, lite, PATH, PATH+lite")
    parser.add_argument("--frontends", default="cpu,vulkan", help="comma-separated frontends, baseline first")
    parser.add_argument("--max-frames", type=int, default=0, help="at most this many frames per run (0: all)")
    parser.add_argument("--threaded", action="store_true", help="frontend and backend on their own threads")
    parser.add_argument("--device", default="", help="Vulkan device of the GPU runs (default: VKVIO_DEVICE or the best)")
    parser.add_argument("--force", action="store_true", help="run despite input checks that refuse")
    parser.add_argument("--timeout", type=float, default=5.0, help="seconds to reach the scheduler")
    args = parser.parse_args(argv)
    if args.configs and (args.config or args.lite):
        parser.error("--configs replaces --config/--lite: give one or the other")
    if args.configs:
        configs: List[Union[str, ConfigSpec]] = [c for c in args.configs.split(",") if c]
    else:
        path = os.path.abspath(args.config) if args.config else None
        configs = [ConfigSpec("default", path, False)]
        if args.lite:
            configs.append(ConfigSpec("lite", path, True))
    frontends = [f for f in args.frontends.split(",") if f]

    def progress(done: int, total: int, outcome: CellOutcome) -> None:
        where = f" on {outcome.host}" if outcome.host else ""
        extra = f": {outcome.error}" if outcome.error else f" ({outcome.seconds:.1f} s)" if outcome.status == "done" else ""
        print(f"[{done}/{total}] {outcome.cell.name} {outcome.status}{where}{extra}", file=sys.stderr, flush=True)

    try:
        result = run(args.datasets, args.calib, args.out, configs, frontends, args.scheduler, args.max_frames,
                     args.threaded, args.device, args.force, args.workers, args.timeout, progress=progress)
    except BatchError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    sys.stdout.write(result.table)
    for o in result.failed:
        print(f"failed: {o.cell.name}: {o.error}")
    n_ok = len(result.outcomes) - len(result.failed)
    print(f"wrote {n_ok} runs, bench.json, table.txt and cameras.txt to {result.out} in {result.wall_time_s:.1f} s")
    if result.failed:
        print(f"error: {len(result.failed)} of {len(result.outcomes)} runs failed (listed in "
              f"{os.path.join(result.out, 'failed.txt')}): {result.failed[0].cell.name}: {result.failed[0].error}",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
