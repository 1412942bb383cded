# SPDX-License-Identifier: BSD-3-Clause
"""VkVIO visual-inertial odometry from Python.

    calib = vkvio.Calibration.load("calib.json")
    odo = vkvio.Odometry(calib, config=None, frontend="cpu")
    odo.push_imu(t_ns, gyro, accel)          # every sample, in time order
    odo.push_frames(t_ns, [img0, img1])      # numpy uint8 / uint16, one per camera
    for r in odo.results(): print(r.t_ns, r.pose and r.pose.position)
"""
import json

from ._vkvio import (Calibration, Dataset, Error, Frame, FrameResult, Frontend, Odometry, Pose,  # noqa: F401
                     __version__, _evaluate_json)


def open_dataset(path, format="auto", topics=(), stamps="header", pair_tolerance_ms=5.0):
    """A dataset folder (EuRoC/ASL, TUM-VI, MSD, KITTI) or ROS bag (.bag, ROS 2 folder) as a sequence
    of Frame (t_ns, images); `imu`, `ground_truth`, `info` describe the rest."""
    return Dataset(str(path), format, list(topics), stamps, pair_tolerance_ms)


def evaluate(estimate, ground_truth, align="se3", rte_delta=6):
    """ATE and RTE (metres) of an estimate against ground truth: each a trajectory file path or an
    N x 8 array (t_ns, px, py, pz, qw, qx, qy, qz). Returns the dict of `vkvio eval --json`."""
    if not isinstance(estimate, str) and hasattr(estimate, "__fspath__"):
        estimate = str(estimate)
    if not isinstance(ground_truth, str) and hasattr(ground_truth, "__fspath__"):
        ground_truth = str(ground_truth)
    return json.loads(_evaluate_json(estimate, ground_truth, align, rte_delta))


def run(dataset, odometry, max_frames=None, on_frame=None):
    """Feeds `dataset` into `odometry` as `vkvio run` does (each frame after the IMU samples up to
    and including the first one at or after it), finishes it and returns every FrameResult."""
    t_imu, gyro, accel = dataset.imu
    n_imu = len(t_imu)
    next_imu = 0
    results = []
    for count, frame in enumerate(dataset):
        if max_frames is not None and count >= max_frames:
            break
        while next_imu < n_imu and (next_imu == 0 or t_imu[next_imu - 1] < frame.t_ns):
            odometry.push_imu(int(t_imu[next_imu]), gyro[next_imu], accel[next_imu])
            next_imu += 1
        odometry.push_frames(frame.t_ns, frame.images)
        results += odometry.results()
        if on_frame is not None:
            on_frame(frame)
    while next_imu < n_imu:
        odometry.push_imu(int(t_imu[next_imu]), gyro[next_imu], accel[next_imu])
        next_imu += 1
    odometry.finish()
    return results + odometry.results()


def trajectory_array(results):
    """N x 8 array (t_ns, px, py, pz, qw, qx, qy, qz) of the results that have a pose."""
    import numpy as np
    rows = [[r.pose.t_ns, *r.pose.position, *r.pose.quaternion_wxyz] for r in results if r.pose is not None]
    return np.array(rows, dtype=np.float64).reshape(-1, 8)
