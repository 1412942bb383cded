# SPDX-License-Identifier: BSD-3-Clause
"""Camera rig and IMU calibration: loaded from a file, or built from a dict or from arrays."""
from __future__ import annotations

import json
import math
import os
import tempfile
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _vkvio
from .errors import CalibrationError, raised_as

PathLike = Union[str, "os.PathLike[str]"]


def _quaternion_xyzw(rotation: npt.NDArray[np.float64], what: str) -> Tuple[float, float, float, float]:
    """Unit quaternion of a rotation matrix (the largest of w, x, y, z is solved for first, so no
    division by a small number)."""
    if abs(np.linalg.det(rotation) - 1.0) > 1e-6 or np.abs(rotation.T @ rotation - np.eye(3)).max() > 1e-6:
        raise CalibrationError(f"{what}: the upper-left 3x3 block is not a rotation (orthonormal, determinant 1)")
    r = rotation
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > max(r[0, 0], r[1, 1], r[2, 2]):
        s = 2.0 * math.sqrt(1.0 + trace)
        q = (0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s)
    elif r[0, 0] >= r[1, 1] and r[0, 0] >= r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = ((r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s)
    elif r[1, 1] >= r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = ((r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = ((r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s)
    w, x, y, z = q
    return float(x), float(y), float(z), float(w)


def _pose_dict(matrix: Any, what: str) -> Dict[str, float]:
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape != (4, 4):
        raise CalibrationError(f"{what}: expected a 4x4 matrix, got shape {m.shape}")
    if not np.all(np.isfinite(m)) or np.abs(m[3] - [0.0, 0.0, 0.0, 1.0]).max() > 1e-9:
        raise CalibrationError(f"{what}: expected a finite rigid transform with last row [0, 0, 0, 1]")
    qx, qy, qz, qw = _quaternion_xyzw(m[:3, :3], what)
    return {"px": float(m[0, 3]), "py": float(m[1, 3]), "pz": float(m[2, 3]), "qx": qx, "qy": qy, "qz": qz, "qw": qw}


def _vector(value: Any, n: int, what: str) -> List[float]:
    v = np.broadcast_to(np.asarray(value, dtype=np.float64), (n,)) if np.ndim(value) == 0 else np.asarray(value, dtype=np.float64)
    if v.shape != (n,):
        raise CalibrationError(f"{what}: expected {n} numbers (or one for all), got shape {v.shape}")
    return [float(x) for x in v]


class Calibration:
    """Camera rig and IMU calibration.

    Build one with :meth:`load` (a file), :meth:`from_dict` (Basalt's JSON layout as a dict) or
    :meth:`from_arrays` (intrinsics, extrinsics and resolution as numbers). Every way goes through
    the library's own reader, so the same checks apply and errors name the field.

    Attributes
    ----------
    num_cameras : int
        Number of cameras of the rig.
    resolution : list of (int, int)
        (width, height) in pixels, per camera.
    T_imu_cam : list of ndarray
        4x4 transform per camera taking points from the camera frame to the IMU frame.
    camera_models : list of str
        Camera model per camera ("pinhole", "pinhole-radtan8", "kb4", "ds", "eucm", "ucm").
    intrinsics : list of dict
        Intrinsic parameters per camera, by name (fx, fy, cx, cy, then the model's own).

    Examples
    --------
    >>> calib = vkvio.Calibration.from_arrays(
    ...     intrinsics=[[400, 400, 376, 240]] * 2, T_imu_cam=[np.eye(4), np.eye(4)],
    ...     resolution=[(752, 480)] * 2)
    >>> calib.num_cameras
    2
    """

    def __init__(self, impl: _vkvio.Calibration) -> None:
        """Wraps a compiled calibration; use :meth:`load`, :meth:`from_dict` or :meth:`from_arrays`."""
        if not isinstance(impl, _vkvio.Calibration):
            raise TypeError("Calibration(): use Calibration.load(path), from_dict(d) or from_arrays(...)")
        self._impl = impl

    @classmethod
    def load(cls, path: PathLike) -> "Calibration":
        """Reads a calibration file.

        Parameters
        ----------
        path : str or path-like
            Basalt calibration JSON, EuRoC folder (``mav0/camN/sensor.yaml``), Kalibr camchain YAML
            or KITTI calib file.

        Raises
        ------
        CalibrationError
            The file is missing or a field is wrong (the message names the file and field).
        """
        with raised_as(CalibrationError):
            return cls(_vkvio.Calibration.load(os.fspath(path)))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], where: str = "<dict>") -> "Calibration":
        """A calibration from Basalt's JSON layout as a dict (with or without the ``value0`` key).

        Parameters
        ----------
        data : mapping
            ``T_imu_cam``, ``intrinsics``, ``resolution`` and optionally the IMU fields
            (``imu_update_rate``, ``accel_noise_std``, ...), as :meth:`to_dict` returns them.
        where : str
            Name used for the source in error messages.

        Raises
        ------
        CalibrationError
            A field is missing or wrong; the message names it.
        """
        if not isinstance(data, Mapping):
            raise CalibrationError(f"{where}: expected a dict in Basalt's calibration layout, got {type(data).__name__}")
        document = dict(data) if "value0" in data else {"value0": dict(data)}
        try:
            text = json.dumps(document, allow_nan=False)
        except (TypeError, ValueError) as error:
            raise CalibrationError(f"{where}: not JSON-serialisable: {error}") from None
        with tempfile.TemporaryDirectory(prefix="vkvio_calib_") as folder:
            path = os.path.join(folder, "calibration.json")
            with open(path, "w") as f:
                f.write(text)
            try:
                return cls(_vkvio.Calibration.load(path))
            except _vkvio.Error as error:
                raise CalibrationError(str(error).replace(path, where)) from None

    @classmethod
    def from_arrays(cls, intrinsics: Sequence[Any], T_imu_cam: Sequence[Any], resolution: Sequence[Tuple[int, int]],
                    camera_model: Union[str, Sequence[str]] = "pinhole", *, imu_update_rate_hz: float = 200.0,
                    accel_noise_std: Any = 0.016, gyro_noise_std: Any = 0.000282, accel_bias_std: Any = 0.001,
                    gyro_bias_std: Any = 0.0001, accel_bias: Any = 0.0, gyro_bias: Any = 0.0,
                    cam_time_offset_ns: int = 0) -> "Calibration":
        """A calibration from numbers.

        Parameters
        ----------
        intrinsics : sequence of array_like
            Per camera, the model's parameters in order (pinhole: fx, fy, cx, cy; kb4: + k1..k4;
            ds: + xi, alpha; eucm: + alpha, beta; pinhole-radtan8: + k1 k2 p1 p2 k3 k4 k5 k6),
            or a dict of them by name.
        T_imu_cam : sequence of array_like
            Per camera, the 4x4 transform from the camera frame to the IMU frame.
        resolution : sequence of (int, int)
            (width, height) in pixels, per camera.
        camera_model : str or sequence of str
            One model for all cameras or one per camera.
        imu_update_rate_hz : float
            IMU sample rate.
        accel_noise_std, gyro_noise_std, accel_bias_std, gyro_bias_std : float or array_like (3,)
            IMU noise densities (m/s^2/sqrt(Hz), rad/s/sqrt(Hz)) and bias random walks.
        accel_bias, gyro_bias : float or array_like (3,)
            Static IMU biases subtracted from the readings.
        cam_time_offset_ns : int
            Camera clock offset (kept, not applied, as in Basalt).

        Raises
        ------
        CalibrationError
            Counts that do not match, a matrix that is not a rigid transform, a parameter the
            model does not have; the message names the camera and the field.
        """
        n = len(intrinsics)
        if len(T_imu_cam) != n or len(resolution) != n:
            raise CalibrationError(f"from_arrays: {n} intrinsics, {len(T_imu_cam)} T_imu_cam and {len(resolution)} "
                                   "resolutions: expected one of each per camera")
        models = [camera_model] * n if isinstance(camera_model, str) else list(camera_model)
        if len(models) != n:
            raise CalibrationError(f"from_arrays: {len(models)} camera models for {n} cameras")
        cams = []
        for i, (params, model) in enumerate(zip(intrinsics, models)):
            with raised_as(CalibrationError):
                names = _vkvio._camera_param_names(model)
            if isinstance(params, Mapping):
                values = dict(params)
            else:
                p = np.asarray(params, dtype=np.float64).ravel()
                if len(p) != len(names):
                    raise CalibrationError(f"from_arrays: intrinsics[{i}] has {len(p)} numbers but a {model} camera has "
                                           f"{len(names)} ({', '.join(names)})")
                values = {name: float(v) for name, v in zip(names, p)}
            cams.append({"camera_type": model, "intrinsics": values})
        accel_b, gyro_b = _vector(accel_bias, 3, "accel_bias"), _vector(gyro_bias, 3, "gyro_bias")
        data = {
            "T_imu_cam": [_pose_dict(T, f"from_arrays: T_imu_cam[{i}]") for i, T in enumerate(T_imu_cam)],
            "intrinsics": cams,
            "resolution": [[int(w), int(h)] for w, h in resolution],
            "calib_accel_bias": accel_b + [0.0] * 6,
            "calib_gyro_bias": gyro_b + [0.0] * 9,
            "imu_update_rate": float(imu_update_rate_hz),
            "accel_noise_std": _vector(accel_noise_std, 3, "accel_noise_std"),
            "gyro_noise_std": _vector(gyro_noise_std, 3, "gyro_noise_std"),
            "accel_bias_std": _vector(accel_bias_std, 3, "accel_bias_std"),
            "gyro_bias_std": _vector(gyro_bias_std, 3, "gyro_bias_std"),
            "cam_time_offset_ns": int(cam_time_offset_ns),
        }
        return cls.from_dict(data, where="from_arrays")

    def to_dict(self) -> Dict[str, Any]:
        """The calibration in Basalt's JSON layout (the ``value0`` object), as :meth:`from_dict` takes it."""
        with tempfile.TemporaryDirectory(prefix="vkvio_calib_") as folder:
            path = os.path.join(folder, "calibration.json")
            self.save(path)
            with open(path) as f:
                document: Dict[str, Any] = json.load(f)
        value: Dict[str, Any] = document["value0"]
        return value

    def save(self, path: PathLike) -> None:
        """Writes Basalt's calibration JSON (read back exactly, to the last bit of every number)."""
        with raised_as(CalibrationError):
            _vkvio._save_calibration_json(self._impl, os.fspath(path))

    @property
    def num_cameras(self) -> int:
        """Number of cameras of the rig."""
        return int(self._impl.num_cameras)

    @property
    def resolution(self) -> List[Tuple[int, int]]:
        """(width, height) in pixels, per camera."""
        return [(int(w), int(h)) for w, h in self._impl.resolution]

    @property
    def T_imu_cam(self) -> List[npt.NDArray[np.float64]]:
        """Per camera, the 4x4 transform taking points from the camera frame to the IMU frame."""
        return list(self._impl.T_imu_cam)

    @property
    def camera_models(self) -> List[str]:
        """Camera model name per camera."""
        return [str(c["camera_type"]) for c in self.to_dict()["intrinsics"]]

    @property
    def intrinsics(self) -> List[Dict[str, float]]:
        """Intrinsic parameters per camera, by name."""
        return [dict(c["intrinsics"]) for c in self.to_dict()["intrinsics"]]

    def __repr__(self) -> str:
        cams = ", ".join(f"{m} {w}x{h}" for m, (w, h) in zip(self.camera_models, self.resolution))
        return f"<vkvio.Calibration {self.num_cameras} cameras: {cams}>"


def unwrap(calib: Any) -> _vkvio.Calibration:
    """The compiled calibration of a Calibration (a compiled one passes unchanged)."""
    if isinstance(calib, Calibration):
        return calib._impl
    if isinstance(calib, _vkvio.Calibration):
        return calib
    raise TypeError(f"calib: expected a vkvio.Calibration, got {type(calib).__name__}")
