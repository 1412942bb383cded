# SPDX-License-Identifier: BSD-3-Clause
"""What the pipeline returns: dataclasses per frame, and NumPy arrays of many frames."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__all__ = ["Pose", "FrameResult", "CameraKeypoints", "RESULT_DTYPE", "results_array", "trajectory_array"]


@dataclass(frozen=True, eq=False)
class Pose:
    """Estimated IMU (body) pose in the world frame at one frame's time.

    Attributes
    ----------
    t_ns : int
        Time of the pose, nanoseconds.
    T_world_imu : ndarray, shape (4, 4)
        Transform taking points from the IMU frame to the world frame.
    position : ndarray, shape (3,)
        Translation of `T_world_imu`, metres.
    quaternion_wxyz : ndarray, shape (4,)
        Rotation of `T_world_imu` as a unit quaternion (w, x, y, z).
    velocity : ndarray, shape (3,)
        IMU velocity in the world frame, m/s.
    bias_gyro, bias_accel : ndarray, shape (3,)
        Estimated IMU biases (rad/s, m/s^2).
    is_keyframe : bool
        Whether the backend kept this frame as a keyframe.
    num_landmarks : int
        Landmarks in the backend's window.
    covariance : ndarray, shape (15, 15), or None
        With ``Odometry(..., covariance=True)``: the marginal covariance of this state, symmetric
        positive definite, in the order position (m, world), rotation (rad, world-frame increment),
        velocity (m/s, world), gyro bias, accel bias; ``covariance[:6, :6]`` is the pose's.
        None when not asked for, and for the first frames after initialisation (not determined yet).
    landmarks_world : ndarray, shape (N, 3), or None
        With ``Odometry(..., landmarks=True)``: the window's landmarks in the world frame, metres
        (N <= num_landmarks: those at a positive inverse distance). None when not asked for.
    """

    t_ns: int
    T_world_imu: npt.NDArray[np.float64]
    position: npt.NDArray[np.float64]
    quaternion_wxyz: npt.NDArray[np.float64]
    velocity: npt.NDArray[np.float64]
    bias_gyro: npt.NDArray[np.float64]
    bias_accel: npt.NDArray[np.float64]
    is_keyframe: bool
    num_landmarks: int
    covariance: Optional[npt.NDArray[np.float64]] = None
    landmarks_world: Optional[npt.NDArray[np.float64]] = None

    @classmethod
    def _from_compiled(cls, p: Any, landmarks: bool = False) -> "Pose":
        """`landmarks`: the odometry was asked for them (the compiled pose holds 0 x 3 otherwise)."""
        return cls(t_ns=int(p.t_ns), T_world_imu=p.T_world_imu, position=p.position,
                   quaternion_wxyz=np.array(p.quaternion_wxyz, dtype=np.float64), velocity=p.velocity,
                   bias_gyro=p.bias_gyro, bias_accel=p.bias_accel, is_keyframe=bool(p.is_keyframe),
                   num_landmarks=int(p.num_landmarks), covariance=p.covariance,
                   landmarks_world=p.landmarks_world if landmarks else None)

    def __repr__(self) -> str:
        x, y, z = self.position
        return f"Pose(t_ns={self.t_ns}, position=[{x:.4f}, {y:.4f}, {z:.4f}] m, is_keyframe={self.is_keyframe})"


@dataclass(frozen=True, eq=False)
class FrameResult:
    """What the pipeline did with one pushed frame.

    Attributes
    ----------
    frame_index : int
        0-based index of the frame in push order.
    t_ns : int
        The frame's time, nanoseconds.
    status : str
        "processed" (through frontend and backend), "frontend_only", "dropped_no_imu",
        "dropped_out_of_order", "dropped_missing_image", "dropped_realtime" or "backend_failed".
    pose : Pose or None
        The estimate, None before initialisation or for a dropped frame.
    tracked_points : tuple of int
        Keypoints the frontend tracked in this frame, per camera.
    num_landmarks : int
        Landmarks in the backend's window.
    is_keyframe : bool
        Whether the frame became a keyframe.
    frontend_ms, backend_ms, end_to_end_ms : float
        Wall-clock time of the frontend, the backend and the whole frame, milliseconds.
    """

    frame_index: int
    t_ns: int
    status: str
    pose: Optional[Pose]
    tracked_points: Tuple[int, ...]
    num_landmarks: int
    is_keyframe: bool
    frontend_ms: float
    backend_ms: float
    end_to_end_ms: float

    @classmethod
    def _from_compiled(cls, r: Any, landmarks: bool = False) -> "FrameResult":
        return cls(frame_index=int(r.frame_index), t_ns=int(r.t_ns), status=str(r.status),
                   pose=None if r.pose is None else Pose._from_compiled(r.pose, landmarks),
                   tracked_points=tuple(int(n) for n in r.tracked_points), num_landmarks=int(r.num_landmarks),
                   is_keyframe=bool(r.is_keyframe), frontend_ms=float(r.frontend_ms), backend_ms=float(r.backend_ms),
                   end_to_end_ms=float(r.end_to_end_ms))

    def __repr__(self) -> str:
        where = "no pose" if self.pose is None else "position=[{:.4f}, {:.4f}, {:.4f}] m".format(*self.pose.position)
        return (f"FrameResult(frame_index={self.frame_index}, t_ns={self.t_ns}, status={self.status!r}, {where}, "
                f"tracked_points={list(self.tracked_points)}, end_to_end_ms={self.end_to_end_ms:.2f})")


@dataclass(frozen=True, eq=False)
class CameraKeypoints:
    """Keypoints of one camera in one frame (also readable as ``kp["ids"]``, as before).

    Attributes
    ----------
    ids : ndarray of uint64, shape (N,)
        Track id per keypoint; the same id in two frames is the same tracked point.
    xy : ndarray of float32, shape (N, 2)
        Pixel position (x right, y down).
    score : ndarray of float32, shape (N,)
        Detector score.
    """

    ids: npt.NDArray[np.uint64]
    xy: npt.NDArray[np.float32]
    score: npt.NDArray[np.float32]

    def __getitem__(self, key: str) -> npt.NDArray[Any]:
        """``kp["ids"]``, ``kp["xy"]``, ``kp["score"]``: the fields by name (the dict of before)."""
        if key not in ("ids", "xy", "score"):
            raise KeyError(key)
        value: npt.NDArray[Any] = getattr(self, key)
        return value

    def __len__(self) -> int:
        return len(self.ids)

    def __repr__(self) -> str:
        return f"CameraKeypoints({len(self.ids)} points)"


RESULT_DTYPE = np.dtype([
    ("frame_index", np.int64), ("t_ns", np.int64), ("status", "U32"), ("has_pose", np.bool_),
    ("position", np.float64, (3,)), ("quaternion_wxyz", np.float64, (4,)), ("velocity", np.float64, (3,)),
    ("tracked_points", np.int64), ("num_landmarks", np.int64), ("is_keyframe", np.bool_),
    ("frontend_ms", np.float64), ("backend_ms", np.float64), ("end_to_end_ms", np.float64),
])
"""Layout of :func:`results_array`: one record per frame (NaN pose fields where there is no pose;
tracked_points summed over the cameras)."""


def results_array(results: Iterable[FrameResult]) -> npt.NDArray[np.void]:
    """Frame results as a NumPy structured array (:data:`RESULT_DTYPE`), one record per frame.

    ``a["position"]`` is then an (N, 3) array, ``a[a["has_pose"]]`` the frames with a pose, and
    ``a["end_to_end_ms"].mean()`` the mean latency.
    """
    items: Sequence[FrameResult] = list(results)
    out = np.zeros(len(items), dtype=RESULT_DTYPE)
    out["position"] = np.nan
    out["quaternion_wxyz"] = np.nan
    out["velocity"] = np.nan
    for i, r in enumerate(items):
        row = out[i]
        row["frame_index"], row["t_ns"], row["status"] = r.frame_index, r.t_ns, r.status
        row["tracked_points"], row["num_landmarks"], row["is_keyframe"] = sum(r.tracked_points), r.num_landmarks, r.is_keyframe
        row["frontend_ms"], row["backend_ms"], row["end_to_end_ms"] = r.frontend_ms, r.backend_ms, r.end_to_end_ms
        if r.pose is not None:
            row["has_pose"] = True
            row["position"], row["quaternion_wxyz"], row["velocity"] = r.pose.position, r.pose.quaternion_wxyz, r.pose.velocity
    return out


def trajectory_array(results: Iterable[Any]) -> npt.NDArray[np.float64]:
    """N x 8 float64 array (t_ns, px, py, pz, qw, qx, qy, qz) of the results that have a pose, the
    layout :func:`vkvio.evaluate` and EuRoC ground truth use (t_ns is exact below 2^53 ns)."""
    rows = [[r.pose.t_ns, *r.pose.position, *r.pose.quaternion_wxyz] for r in results if r.pose is not None]
    return np.array(rows, dtype=np.float64).reshape(-1, 8)
