# SPDX-License-Identifier: BSD-3-Clause
"""Datasets and bags as sequences of frames; feeding one through the pipeline; evaluation."""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterator, List, NamedTuple, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _vkvio
from .errors import DatasetError, Error, InputError, raised_as
from .results import FrameResult

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["Frame", "ImuSamples", "Dataset", "open_dataset", "run", "evaluate"]

IMAGE_DTYPES = ("uint16", "uint8")


@dataclass(frozen=True, eq=False)
class Frame:
    """One synchronised frame set of a dataset.

    Attributes
    ----------
    t_ns : int
        Time of the frame (camera 0), nanoseconds.
    index : int
        0-based index in the dataset.
    images : list of ndarray
        One (height, width) image per camera: uint16 (8-bit data as value << 8, the library's
        layout) or, with ``image_dtype="uint8"``, the 8-bit values themselves.
    """

    t_ns: int
    index: int
    images: List[npt.NDArray[Any]]

    def __repr__(self) -> str:
        shapes = ", ".join(f"{im.shape[1]}x{im.shape[0]} {im.dtype}" for im in self.images)
        return f"Frame(index={self.index}, t_ns={self.t_ns}, images=[{shapes}])"


class ImuSamples(NamedTuple):
    """All IMU samples of a dataset (a tuple: ``t, gyro, accel = dataset.imu`` works)."""

    t_ns: npt.NDArray[np.int64]
    """Sample times, nanoseconds, shape (N,)."""
    gyro: npt.NDArray[np.float64]
    """Angular velocity, rad/s, shape (N, 3)."""
    accel: npt.NDArray[np.float64]
    """Specific force, m/s^2, shape (N, 3)."""


def _to_uint8(images: List[npt.NDArray[np.uint16]], index: int) -> List[npt.NDArray[Any]]:
    out = []
    for cam, im in enumerate(images):
        if np.any(im & 0xFF):
            raise DatasetError(f"frame {index}, camera {cam}: the image has 16-bit data, which uint8 would cut: "
                               "open the dataset with image_dtype='uint16'")
        out.append((im >> 8).astype(np.uint8))
    return out


class Dataset:
    """A dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI) or ROS bag, read as a sequence of frames.

    Frames are decoded on demand: ``len(ds)``, ``ds[i]`` and ``for frame in ds`` (decoded ahead
    on a thread). Use :func:`open_dataset` to make one.

    Attributes
    ----------
    info : dict
        format, path, num_cameras, camera_names, resolution, num_frames, notes.
    timestamps_ns : ndarray of int64
        Time of every frame.
    imu : ImuSamples
        Every IMU sample (t_ns, gyro, accel).
    ground_truth : ndarray, shape (N, 8)
        t_ns, px, py, pz, qw, qx, qy, qz (empty when the dataset has none).
    image_dtype : str
        "uint16" or "uint8", the dtype frames come in.
    """

    def __init__(self, path: PathLike, format: str = "auto", topics: Sequence[str] = (), stamps: str = "header",
                 pair_tolerance_ms: float = 5.0, image_dtype: str = "uint16") -> None:
        if image_dtype not in IMAGE_DTYPES:
            raise InputError(f"image_dtype {image_dtype!r}: expected 'uint16' or 'uint8'")
        if isinstance(topics, str):
            raise InputError(f"topics {topics!r}: expected a list of topic names, not one string")
        self.image_dtype = image_dtype
        self._path = os.fspath(path)
        with raised_as(DatasetError):
            self._impl = _vkvio.Dataset(self._path, format, list(topics), stamps, float(pair_tolerance_ms))

    def _frame(self, f: Any) -> Frame:
        images = list(f.images)
        if self.image_dtype == "uint8":
            images = _to_uint8(images, int(f.index))
        return Frame(t_ns=int(f.t_ns), index=int(f.index), images=images)

    def __len__(self) -> int:
        return int(len(self._impl))

    def __getitem__(self, index: int) -> Frame:
        """Frame `index` (negative counts from the end). Raises IndexError past the end."""
        if isinstance(index, (bool, np.bool_)) or not isinstance(index, (int, np.integer)):
            raise TypeError(f"dataset index: expected an integer, got {type(index).__name__}")
        with raised_as(DatasetError):
            return self._frame(self._impl[int(index)])

    def __iter__(self) -> Iterator[Frame]:
        """Every frame in order, decoded one ahead on a background thread."""
        with raised_as(DatasetError):
            iterator = iter(self._impl)
        while True:
            try:
                with raised_as(DatasetError):
                    f = next(iterator)
            except StopIteration:
                return
            yield self._frame(f)

    @property
    def info(self) -> Dict[str, Any]:
        """format, path, num_cameras, camera_names, resolution, num_frames, notes."""
        return dict(self._impl.info)

    @property
    def timestamps_ns(self) -> npt.NDArray[np.int64]:
        """Time of every frame, nanoseconds."""
        return np.asarray(self._impl.timestamps_ns)

    @property
    def imu(self) -> ImuSamples:
        """Every IMU sample: (t_ns [N], gyro [N, 3] rad/s, accel [N, 3] m/s^2)."""
        t, gyro, accel = self._impl.imu
        return ImuSamples(t, gyro, accel)

    @property
    def ground_truth(self) -> npt.NDArray[np.float64]:
        """[N, 8]: t_ns, px, py, pz, qw, qx, qy, qz (t_ns as float64, exact below 2^53 ns)."""
        return np.asarray(self._impl.ground_truth)

    @property
    def path(self) -> str:
        """The folder or bag the dataset was opened from."""
        return self._path

    def __repr__(self) -> str:
        i = self.info
        return (f"<vkvio.Dataset {i['format']} {self._path!r}: {i['num_frames']} frames, {i['num_cameras']} cameras "
                f"{i['resolution']}, {len(self.imu.t_ns)} IMU samples>")


def open_dataset(path: PathLike, format: str = "auto", topics: Sequence[str] = (), stamps: str = "header",
                 pair_tolerance_ms: float = 5.0, image_dtype: str = "uint16") -> Dataset:
    """Opens a dataset folder or ROS bag.

    Parameters
    ----------
    path : str or path-like
        EuRoC/ASL, TUM-VI, MSD or KITTI folder, ROS 1 ``.bag`` file or ROS 2 bag folder.
    format : str
        "auto" (from the layout), or the format's name.
    topics : sequence of str
        Bags: IMU topic then camera topics in camera order (default: the one IMU topic and every
        image topic, sorted by name).
    stamps : {"header", "bag"}
        Bags: the messages' header stamps or the recorder's receive times.
    pair_tolerance_ms : float
        Bags: how far apart two cameras' images may be to form one frame.
    image_dtype : {"uint16", "uint8"}
        The dtype frames come in. "uint16" (default, as before) holds 8-bit data as value << 8;
        "uint8" gives the 8-bit values and raises DatasetError for a frame with 16-bit data.

    Raises
    ------
    DatasetError
        The path is missing, of no known layout, or damaged (the message names the file).
    """
    return Dataset(path, format, topics, stamps, pair_tolerance_ms, image_dtype)


def run(dataset: Dataset, odometry: Any, max_frames: Optional[int] = None,
        on_frame: Optional[Callable[[Frame], Any]] = None,
        progress: Optional[Callable[[int, int], Any]] = None) -> List[FrameResult]:
    """Feeds a dataset through an Odometry as ``vkvio run`` does and finishes it.

    Each frame is pushed after the IMU samples up to and including the first one at or after it;
    with ``sync=True`` the trajectory is bit for bit the one of ``vkvio run --sync``.

    Parameters
    ----------
    dataset : Dataset
    odometry : Odometry
    max_frames : int, optional
        Stop after this many frames.
    on_frame : callable, optional
        Called with each :class:`Frame` after it was pushed.
    progress : callable, optional
        Called as ``progress(frames_done, frames_total)`` after each frame.

    Returns
    -------
    list of FrameResult
        Every result not already handed to the odometry's ``on_result``.

    Raises
    ------
    DatasetError
        The dataset has no IMU samples, or a frame cannot be read.
    """
    t_imu, gyro, accel = dataset.imu
    n_imu = len(t_imu)
    if n_imu == 0:
        raise DatasetError(f"{dataset.path}: the dataset has no IMU samples; the odometry needs them "
                           "(vkvio.Frontend tracks images alone)")
    if max_frames is not None and (isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 0):
        raise InputError(f"max_frames {max_frames!r}: expected an integer >= 0 or None")
    total = len(dataset) if max_frames is None else min(max_frames, len(dataset))
    next_imu = 0
    results: List[FrameResult] = []
    for count, frame in enumerate(dataset):
        if count >= total:
            break
        while next_imu < n_imu and (next_imu == 0 or t_imu[next_imu - 1] < frame.t_ns):
            odometry.push_imu(int(t_imu[next_imu]), gyro[next_imu], accel[next_imu])
            next_imu += 1
        odometry.push_frames(frame.t_ns, frame.images)
        results += odometry.results()
        if on_frame is not None:
            on_frame(frame)
        if progress is not None:
            progress(count + 1, total)
    while next_imu < n_imu:
        odometry.push_imu(int(t_imu[next_imu]), gyro[next_imu], accel[next_imu])
        next_imu += 1
    odometry.finish()
    rest: List[FrameResult] = odometry.results()
    return results + rest


def evaluate(estimate: Union[PathLike, npt.ArrayLike], ground_truth: Union[PathLike, npt.ArrayLike],
             align: str = "se3", rte_delta: int = 6) -> Dict[str, Any]:
    """ATE and RTE (metres) of an estimate against ground truth.

    Parameters
    ----------
    estimate, ground_truth : str, path-like or array_like (N, 8)
        Trajectory files, or arrays of t_ns, px, py, pz, qw, qx, qy, qz.
    align : {"se3", "sim3", "none", ...}
        Alignment of the estimate before the errors are taken.
    rte_delta : int
        Frames between the pairs of the relative error.

    Returns
    -------
    dict
        The object of ``vkvio eval --json``: ``ate_rmse_m``, ``rte_rmse_m``, ``n``, ...

    Raises
    ------
    Error
        A file that cannot be read, an array that is not N x 8, no poses in common.
    """
    def arg(value: Any) -> Any:
        return os.fspath(value) if isinstance(value, os.PathLike) else value
    with raised_as(Error):
        result: Dict[str, Any] = json.loads(_vkvio._evaluate_json(arg(estimate), arg(ground_truth), align, rte_delta))
    return result
