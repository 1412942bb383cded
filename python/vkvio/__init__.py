# SPDX-License-Identifier: BSD-3-Clause
"""VkVIO visual-inertial odometry from Python.

    import vkvio
    calib = vkvio.Calibration.load("calib.json")
    odo = vkvio.Odometry(calib, config=None, frontend="cpu")
    odo.push_imu(t_ns, gyro, accel)          # every sample, in time order
    odo.push_frames(t_ns, [img0, img1])      # numpy uint8 / uint16, one per camera
    for r in odo.results(): print(r.t_ns, r.pose and r.pose.position)

Whole recordings: ``vkvio.run(vkvio.open_dataset(path), odo)``; many recordings and configs on a
Dask cluster: :mod:`vkvio.batch`. Guide: docs/python.md.
"""
from ._vkvio import __version__
from .calibration import Calibration
from .dataset import Dataset, Frame, ImuSamples, evaluate, open_dataset, run
from .errors import (BatchError, CalibrationError, ConfigError, DatasetError, Error, InputError, OrderError,
                     PipelineError)
from .odometry import Frontend, Odometry
from .results import RESULT_DTYPE, CameraKeypoints, FrameResult, Pose, results_array, trajectory_array

__all__ = ["__version__", "Calibration", "Dataset", "Frame", "ImuSamples", "evaluate", "open_dataset", "run",
           "Error", "BatchError", "CalibrationError", "ConfigError", "DatasetError", "InputError", "OrderError",
           "PipelineError", "Frontend", "Odometry", "RESULT_DTYPE", "CameraKeypoints", "FrameResult", "Pose",
           "results_array", "trajectory_array"]
