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
import os
import sys
import time
import uuid
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

from ._batch_grid import BatchResult, Cell, CellOutcome, ConfigSpec, PathLike, make_grid, parse_config
from ._batch_grid import dataset_name as dataset_name
from ._batch_output import is_finished, make_table, write_run_directory
from ._batch_worker import KILL_WORKER_ENV as KILL_WORKER_ENV
from ._batch_worker import distributed_module, find_app
from ._batch_worker import run_cell as run_cell
from .errors import BatchError

__all__ = ["ConfigSpec", "Cell", "CellOutcome", "BatchResult", "parse_config", "make_grid", "run", "main"]


def _connect(scheduler: Any, n_workers: int, timeout_s: float) -> Any:
    """(client, cluster or None) for a scheduler address, a Client, or None (a local cluster)."""
    dist = distributed_module()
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
        if is_finished(cell, out_dir):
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
            as_completed = distributed_module().as_completed
            offered = {k for w in client.scheduler_info()["workers"].values() for k in (w.get("resources") or {})}
            futures = {}
            for cell in todo:
                resources = {gpu_resource: 1} if cell.uses_gpu and gpu_resource else None
                if resources and gpu_resource not in offered:
                    report(CellOutcome(cell, "failed", error=f"no Dask worker offers the resource {gpu_resource} "
                                       f"(start GPU workers with dask-worker ... --resources {gpu_resource}=1)"))
                    continue
                key = f"vkvio-cell-{cell.name}-{batch_id}"
                distributed_module().Variable(f"{key}-attempts", client=client).set(0)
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
                    write_run_directory(cell, r["files"], out_dir)
                report(outcome)
        finally:
            for cell in todo:
                try:
                    distributed_module().Variable(f"vkvio-cell-{cell.name}-{batch_id}-attempts", client=client).delete()
                except Exception:  # nothing to delete: the cell never started
                    pass
            if client is not scheduler:  # made here (an address or a local cluster): closed here
                client.close()
            if cluster is not None:
                cluster.close()

    result = BatchResult(out_dir, [outcomes[c] for c in cells])
    finished_dirs = [os.path.join(out_dir, o.cell.name) for o in result.outcomes if o.status != "failed"]
    failed_lines = "".join(f"failed: {o.cell.name}: {o.error}\n" for o in result.failed)
    with open(os.path.join(out_dir, "failed.txt.tmp"), "w") as f:
        f.write(failed_lines)
    os.replace(os.path.join(out_dir, "failed.txt.tmp"), os.path.join(out_dir, "failed.txt"))
    if finished_dirs:
        result.table = make_table(app, finished_dirs, out_dir)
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
