# SPDX-License-Identifier: BSD-3-Clause
"""The VIO pipeline and the frontend alone, with every input checked at the call that passes it."""
from __future__ import annotations

import os
from typing import Any, Callable, List, Optional, Sequence, Union

from . import _checks, _vkvio
from .calibration import Calibration, unwrap
from .errors import ConfigError, Error, OrderError, PipelineError, raised_as
from .results import CameraKeypoints, FrameResult

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["Odometry", "Frontend"]


def _config_path(config: Optional[PathLike]) -> Optional[str]:
    if config is None:
        return None
    path = os.fspath(config)
    if not os.path.isfile(path):
        raise ConfigError(f"config {path}: no such file (expected a Basalt config JSON, or None for the defaults)")
    return path


class Odometry:
    """The visual-inertial odometry pipeline: push IMU samples and frames, get poses.

    Parameters
    ----------
    calib : Calibration
        The rig the images and IMU samples come from.
    config : str or path-like, optional
        Basalt config JSON (``config.optical_flow_*`` and ``config.vio_*`` keys); None for the
        defaults.
    frontend : {"cpu", "vulkan"}
        Which frontend tracks the images.
    sync : bool
        Frontend and backend on the caller's thread: the same output bit for bit on every run (and
        the same as ``vkvio run --sync``). Otherwise they run on their own threads, frames in
        flight while Python pushes the next.
    preset : {"default", "lite"}
        "lite" is the small computer's configuration (fewer points, iterations and keyframes).
    on_result : callable, optional
        Called with each :class:`FrameResult` on the caller's thread, from :meth:`push_frames`
        and :meth:`finish`. Without it, results wait for :meth:`results`.
    strict : bool
        True (default): an IMU sample or frame not after the previous one, or a frame before any
        IMU sample, raises :class:`OrderError`. False: the library's behaviour, such input is
        dropped with a warning on stderr.
    covariance : bool
        Each pose carries its 15 x 15 marginal covariance (:attr:`Pose.covariance`, as
        ``vkvio run --covariance``); costs about one more linearisation per frame, so off by default.
    landmarks : bool
        Each pose carries the window's landmarks in the world frame (:attr:`Pose.landmarks_world`,
        N x 3 metres); off by default.

    Raises
    ------
    ConfigError
        The config file, preset or frontend cannot be set up (e.g. no Vulkan device).

    Examples
    --------
    >>> odo = vkvio.Odometry(calib, frontend="cpu", sync=True)
    >>> odo.push_imu(t_ns, gyro, accel)          # every sample, in time order
    >>> odo.push_frames(t_ns, [left, right])     # uint8 or uint16 images, one per camera
    >>> for r in odo.results(): print(r.t_ns, r.pose)
    """

    def __init__(self, calib: Union[Calibration, Any], config: Optional[PathLike] = None, frontend: str = "cpu",
                 sync: bool = False, preset: str = "default",
                 on_result: Optional[Callable[[FrameResult], Any]] = None, strict: bool = True,
                 covariance: bool = False, landmarks: bool = False) -> None:
        if on_result is not None and not callable(on_result):
            raise TypeError(f"on_result: expected a callable or None, got {type(on_result).__name__}")
        self._calib = calib if isinstance(calib, Calibration) else Calibration(unwrap(calib))
        self._resolution = self._calib.resolution
        self._on_result = on_result
        self._strict = bool(strict)
        self._order = _checks.Ordering()
        self._finished = False
        self._pushed_frames = 0
        self._sync = bool(sync)
        self._landmarks = bool(landmarks)
        forward = None if on_result is None else (lambda r: on_result(FrameResult._from_compiled(r, self._landmarks)))
        with raised_as(ConfigError):
            self._impl = _vkvio.Odometry(unwrap(calib), _config_path(config), frontend, self._sync, preset, forward,
                                         bool(covariance), self._landmarks)

    def push_imu(self, t_ns: int, gyro: Any, accel: Any) -> None:
        """Pushes one IMU sample.

        Parameters
        ----------
        t_ns : int
            Sample time, nanoseconds; after the previous sample's.
        gyro : array_like, shape (3,)
            Angular velocity in the IMU frame, rad/s.
        accel : array_like, shape (3,)
            Specific force in the IMU frame, m/s^2.

        Raises
        ------
        InputError
            A value that is not an integer time or three finite numbers.
        OrderError
            ``t_ns`` is not after the previous sample's (with ``strict``).
        """
        self._check_open("push_imu")
        t = _checks.timestamp(t_ns, "push_imu: t_ns")
        g = _checks.vector3(gyro, "push_imu: gyro")
        a = _checks.vector3(accel, "push_imu: accel")
        if self._strict:
            self._order.imu(t)
        with raised_as(PipelineError):
            self._impl.push_imu(t, g, a)

    def push_frames(self, t_ns: int, images: Sequence[Any]) -> None:
        """Pushes one synchronised frame: an image per camera, taken at ``t_ns``.

        Parameters
        ----------
        t_ns : int
            Frame time, nanoseconds; after the previous frame's, and after at least one IMU
            sample has been pushed (push the samples up to and one at or after the frame first).
        images : sequence of ndarray
            One 2-D (height, width) uint8 or uint16 array per camera, of the calibration's
            resolution. 8-bit values are used as they are (stored as value << 8); any strides are
            read, so views and slices need no copy.

        Raises
        ------
        InputError
            A wrong count, shape, dtype or memory layout of images (the message names the camera).
        OrderError
            ``t_ns`` not after the previous frame's, or no IMU sample pushed yet (with ``strict``).
        PipelineError
            The pipeline failed on an earlier frame (its message).
        """
        self._check_open("push_frames")
        t = _checks.timestamp(t_ns, "push_frames: t_ns")
        checked = _checks.images(images, "push_frames: images", self._resolution)
        if self._strict:
            self._order.frame(t)
        self._pushed_frames += 1
        with raised_as(PipelineError):
            self._impl.push_frames(t, checked)

    def finish(self) -> None:
        """No more input: processes what is still queued (results go to ``on_result`` or wait for
        :meth:`results`). Calling it again does nothing."""
        if self._finished:
            return
        self._finished = True
        with raised_as(PipelineError):
            self._impl.finish()

    def results(self) -> List[FrameResult]:
        """The results ready since the last call, in frame order (empty with ``on_result``)."""
        with raised_as(PipelineError):
            return [FrameResult._from_compiled(r, self._landmarks) for r in self._impl.results()]

    @property
    def calibration(self) -> Calibration:
        """The rig calibration the pipeline was made with."""
        return self._calib

    @property
    def frontend_name(self) -> str:
        """Name of the frontend in use ("cpu" or "vulkan")."""
        return str(self._impl.frontend_name)

    @property
    def health(self) -> str:
        """"tracking", "reinitialising" or "not initialised", with the reason when there is one."""
        return str(self._impl.health)

    @property
    def frames_pushed(self) -> int:
        """Number of frames pushed so far."""
        return self._pushed_frames

    def _check_open(self, what: str) -> None:
        if self._finished:
            raise Error(f"{what}: the odometry is finished (finish() was called): make a new Odometry for more input")

    def __repr__(self) -> str:
        mode = "sync" if self._sync else "threaded"
        return (f"<vkvio.Odometry {self.frontend_name} frontend, {mode}, {self._calib.num_cameras} cameras, "
                f"{self._pushed_frames} frames pushed, {self.health}{', finished' if self._finished else ''}>")


class Frontend:
    """The image frontend alone: keypoints detected and tracked from frame to frame.

    Parameters
    ----------
    calib : Calibration
        The rig the images come from.
    config : str or path-like, optional
        Basalt config JSON; None for the defaults.
    kind : {"cpu", "vulkan"}
        Which implementation (the two detect the same points; tracking agrees to rounding).
    preset : {"default", "lite"}
        The configuration preset.

    Raises
    ------
    ConfigError
        The config, preset or frontend cannot be set up.
    """

    def __init__(self, calib: Union[Calibration, Any], config: Optional[PathLike] = None, kind: str = "cpu",
                 preset: str = "default") -> None:
        self._calib = calib if isinstance(calib, Calibration) else Calibration(unwrap(calib))
        self._resolution = self._calib.resolution
        self._last_t_ns: Optional[int] = None
        with raised_as(ConfigError):
            self._impl = _vkvio.Frontend(unwrap(calib), _config_path(config), kind, preset)

    def process(self, t_ns: int, images: Sequence[Any]) -> List[CameraKeypoints]:
        """Tracks one frame.

        Parameters
        ----------
        t_ns : int
            Frame time, nanoseconds, after the previous frame's.
        images : sequence of ndarray
            One 2-D uint8 or uint16 image per camera (as :meth:`Odometry.push_frames`).

        Returns
        -------
        list of CameraKeypoints
            Per camera: ``ids`` (uint64), ``xy`` (N x 2 float32 pixels), ``score``.

        Raises
        ------
        InputError, OrderError, PipelineError
        """
        t = _checks.timestamp(t_ns, "process: t_ns")
        checked = _checks.images(images, "process: images", self._resolution)
        if self._last_t_ns is not None and t <= self._last_t_ns:
            raise OrderError(f"process: t_ns {t} is not after the previous frame's t_ns {self._last_t_ns}")
        with raised_as(PipelineError):
            cams = self._impl.process(t, checked)
        self._last_t_ns = t
        return [CameraKeypoints(ids=c["ids"], xy=c["xy"], score=c["score"]) for c in cams]

    @property
    def last_times_ms(self) -> dict[str, float]:
        """Stage times of the last frame, milliseconds: pyramid, tracking, detection, matching, total."""
        return {str(k): float(v) for k, v in self._impl.last_times_ms.items()}

    @property
    def name(self) -> str:
        """Name of the frontend ("cpu" or "vulkan")."""
        return str(self._impl.name)

    def __repr__(self) -> str:
        return f"<vkvio.Frontend {self.name}, {self._calib.num_cameras} cameras>"
