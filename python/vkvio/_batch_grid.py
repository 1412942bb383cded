# SPDX-License-Identifier: BSD-3-Clause
"""vkvio.batch's grid: the cells (sequence x config x frontend) to run, and what became of them."""
from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Union

from .errors import BatchError

PathLike = Union[str, "os.PathLike[str]"]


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
