# SPDX-License-Identifier: BSD-3-Clause
"""Checks of what callers push into the pipeline, so that a mistake is a one-line InputError or
OrderError naming the argument, what it got and what was expected, raised at the call that made it
(not later from a pipeline thread, and not a frame silently dropped)."""
from __future__ import annotations

import numbers
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from .errors import InputError, OrderError

INT64_MIN = -(2**63)
INT64_MAX = 2**63 - 1


def timestamp(value: Any, what: str) -> int:
    """An integer nanosecond timestamp (Python or numpy integer; not bool, not float)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise InputError(f"{what}: expected an integer timestamp in nanoseconds, got {type(value).__name__} {value!r}")
    t = int(value)
    if not INT64_MIN <= t <= INT64_MAX:
        raise InputError(f"{what}: {t} does not fit a signed 64-bit nanosecond timestamp")
    return t


def vector3(value: Any, what: str) -> Tuple[float, float, float]:
    """Three finite numbers (a list, tuple or numpy array of shape (3,))."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{what}: expected 3 numbers, got {type(value).__name__} {value!r}") from None
    if array.shape != (3,):
        raise InputError(f"{what}: expected shape (3,), got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"{what}: {array.tolist()} is not finite")
    return float(array[0]), float(array[1]), float(array[2])


def image(value: Any, what: str, expected_hw: Optional[Tuple[int, int]]) -> npt.NDArray[Any]:
    """A 2-D uint8 or uint16 numpy image of the calibration's size. Any strides are read (views,
    slices, transposes); an array whose elements are not aligned in memory is refused."""
    if not isinstance(value, np.ndarray):
        raise InputError(f"{what}: expected a numpy array (height, width), got {type(value).__name__}")
    if value.ndim == 3 and value.shape[2] == 1:
        raise InputError(f"{what}: shape {value.shape} has a channel axis: pass image[:, :, 0]")
    if value.ndim == 3:
        raise InputError(f"{what}: shape {value.shape} is a {value.shape[2]}-channel image: convert it to grey "
                         "(one channel) first")
    if value.ndim != 2:
        raise InputError(f"{what}: expected a 2-D (height, width) array, got {value.ndim} dimensions, shape {value.shape}")
    if value.dtype not in (np.dtype(np.uint8), np.dtype(np.uint16)):
        hint = ""
        if value.dtype.kind in "iub" or value.dtype.kind == "f":
            hint = " (convert with image.astype(np.uint8) for 0..255 values, np.uint16 for 0..65535)"
        if value.dtype.kind == "u" and value.dtype.itemsize == 2:
            hint = " (byte-swapped: use image.astype(np.uint16))"
        raise InputError(f"{what}: dtype {value.dtype.str if value.dtype.kind == 'u' else value.dtype} is not handled, "
                         f"expected uint8 or uint16{hint}")
    if not value.flags.aligned:
        raise InputError(f"{what}: the array's elements are not aligned in memory (strides {value.strides}): "
                         "pass np.ascontiguousarray(image)")
    if value.shape[0] == 0 or value.shape[1] == 0:
        raise InputError(f"{what}: the image is empty, shape {value.shape}")
    if expected_hw is not None and value.shape != expected_hw:
        raise InputError(f"{what}: shape {value.shape} (height, width) but the calibration's resolution is "
                         f"{expected_hw[1]}x{expected_hw[0]}, i.e. shape {expected_hw}")
    return value


def images(values: Any, what: str, resolution: Sequence[Tuple[int, int]]) -> List[npt.NDArray[Any]]:
    """One image per camera of the calibration; `resolution` is (width, height) per camera."""
    if isinstance(values, np.ndarray) or not isinstance(values, Sequence) or isinstance(values, (str, bytes)):
        raise InputError(f"{what}: expected a list of 2-D numpy images, one per camera, got {type(values).__name__}")
    if len(values) != len(resolution):
        raise InputError(f"{what}: {len(values)} images but the calibration has {len(resolution)} cameras")
    return [image(v, f"{what}[{i}]", (h, w)) for i, (v, (w, h)) in enumerate(zip(values, resolution))]


class Ordering:
    """The time order of what an Odometry was given: IMU samples and frames each strictly after
    the previous one, and no frame before the first IMU sample."""

    def __init__(self) -> None:
        self.last_imu_t_ns: Optional[int] = None
        self.last_frame_t_ns: Optional[int] = None

    def imu(self, t_ns: int) -> None:
        if self.last_imu_t_ns is not None and t_ns <= self.last_imu_t_ns:
            raise OrderError(f"push_imu: t_ns {t_ns} is not after the previous IMU sample's t_ns {self.last_imu_t_ns} "
                             f"({'the same time' if t_ns == self.last_imu_t_ns else 'going backwards'}): samples must "
                             "come in increasing time")
        self.last_imu_t_ns = t_ns

    def frame(self, t_ns: int) -> None:
        if self.last_imu_t_ns is None:
            raise OrderError(f"push_frames: frame at t_ns {t_ns} before any IMU sample: push_imu() the samples up to "
                             "(and one at or after) the frame's time first")
        if self.last_frame_t_ns is not None and t_ns <= self.last_frame_t_ns:
            raise OrderError(f"push_frames: t_ns {t_ns} is not after the previous frame's t_ns {self.last_frame_t_ns} "
                             f"({'the same time' if t_ns == self.last_frame_t_ns else 'going backwards'}): frames "
                             "must come in increasing time")
        self.last_frame_t_ns = t_ns
