# SPDX-License-Identifier: BSD-3-Clause
"""The Python API's polish: docstrings, reprs, typed exceptions, calibrations from arrays and dicts,
uint8 frames, structured results, the progress callback, input checks and the type stubs."""
import inspect
import os
import pydoc
import subprocess
import sys

import numpy as np
import pytest
from conftest import SOURCE_DIR

import vkvio
import vkvio.batch


def public_members(cls):
    for name, member in vars(cls).items():
        # __init__'s parameters are in the class docstring (NumPy's convention).
        if not name.startswith("_") or name in ("__getitem__", "__iter__"):
            yield name, member


def test_every_public_class_method_and_property_has_a_docstring():
    missing = []
    for module in (vkvio, vkvio.batch):
        for name in module.__all__:
            obj = getattr(module, name)
            if not (inspect.isclass(obj) or inspect.isfunction(obj)):
                continue
            if not (obj.__doc__ or "").strip():
                missing.append(f"{module.__name__}.{name}")
            if inspect.isclass(obj) and not issubclass(obj, BaseException):
                for member_name, member in public_members(obj):
                    if isinstance(member, (property, staticmethod, classmethod)) or inspect.isfunction(member):
                        doc = (member.__func__ if isinstance(member, (staticmethod, classmethod)) else member).__doc__
                        if not (doc or "").strip():
                            missing.append(f"{module.__name__}.{name}.{member_name}")
    assert missing == []
    page = pydoc.render_doc(vkvio.Odometry, renderer=pydoc.plaintext)
    for section in ("Parameters", "Raises", "push_frames", "OrderError", "frontend_name"):
        assert section in page


def test_reprs_say_what_an_object_is(synthetic, calib):
    assert repr(calib) == "<vkvio.Calibration 2 cameras: pinhole 752x480, pinhole 752x480>"
    ds = vkvio.open_dataset(synthetic)
    assert "30 frames, 2 cameras" in repr(ds) and repr(ds).startswith("<vkvio.Dataset euroc")
    assert repr(ds[0]).startswith("Frame(index=0, t_ns=") and "752x480 uint16" in repr(ds[0])
    odo = vkvio.Odometry(calib, sync=True)
    assert repr(odo).startswith("<vkvio.Odometry cpu frontend, sync, 2 cameras, 0 frames pushed, not initialised")
    results = vkvio.run(ds, odo, max_frames=12)
    assert "12 frames pushed" in repr(odo) and "finished" in repr(odo)
    last = results[-1]
    assert repr(last).startswith(f"FrameResult(frame_index=11, t_ns={last.t_ns}, status='processed', position=[")
    assert repr(last.pose).startswith(f"Pose(t_ns={last.t_ns}, position=[")
    keypoints = vkvio.Frontend(calib).process(ds[0].t_ns, ds[0].images)
    assert repr(keypoints[0]) == f"CameraKeypoints({len(keypoints[0].ids)} points)"
    assert keypoints[0]["ids"] is keypoints[0].ids  # the dict-style access of before still works


def test_calibration_from_arrays_and_dict_equal_the_file(calib):
    d = calib.to_dict()
    assert vkvio.Calibration.from_dict(d).to_dict() == d
    assert vkvio.Calibration.from_dict({"value0": d}).to_dict() == d
    built = vkvio.Calibration.from_arrays(
        intrinsics=[[400, 400, 376, 240], {"fx": 400, "fy": 400, "cx": 376, "cy": 240}],
        T_imu_cam=calib.T_imu_cam, resolution=calib.resolution,
        accel_bias=d["calib_accel_bias"][:3], gyro_bias=d["calib_gyro_bias"][:3])
    b = built.to_dict()
    for key in ("T_imu_cam", "intrinsics", "resolution", "calib_accel_bias", "calib_gyro_bias", "imu_update_rate",
                "accel_noise_std", "gyro_noise_std", "accel_bias_std", "gyro_bias_std"):
        assert b[key] == d[key], key
    assert built.camera_models == ["pinhole", "pinhole"] and built.intrinsics[1]["cx"] == 376.0
    # A rotated camera: the 4x4 comes back as given (rotation matrix -> quaternion -> matrix).
    angle = 2.5
    T = np.eye(4)
    T[:3, :3] = [[np.cos(angle), 0, np.sin(angle)], [0, 1, 0], [-np.sin(angle), 0, np.cos(angle)]]
    T[:3, 3] = [0.1, -0.2, 0.3]
    kb4 = vkvio.Calibration.from_arrays([[380, 381, 376, 240, 0.1, -0.01, 0.002, -0.0003]], [T], [(752, 480)],
                                        camera_model="kb4")
    assert np.abs(kb4.T_imu_cam[0] - T).max() < 1e-12
    assert kb4.camera_models == ["kb4"] and kb4.intrinsics[0]["k4"] == -0.0003


def test_calibration_errors_name_the_field(calib):
    d = calib.to_dict()
    del d["intrinsics"]
    with pytest.raises(vkvio.CalibrationError, match="^<dict>: .*intrinsics") as info:
        vkvio.Calibration.from_dict(d)
    assert "vkvio_calib_" not in str(info.value)  # the temporary file is not named
    with pytest.raises(vkvio.CalibrationError, match=r"intrinsics\[0\] has 3 numbers but a pinhole camera has 4 "
                       r"\(fx, fy, cx, cy\)"):
        vkvio.Calibration.from_arrays([[1, 2, 3]], [np.eye(4)], [(752, 480)])
    with pytest.raises(vkvio.CalibrationError, match='camera_type "fisheye" is not supported'):
        vkvio.Calibration.from_arrays([[1, 2, 3, 4]], [np.eye(4)], [(752, 480)], camera_model="fisheye")
    with pytest.raises(vkvio.CalibrationError, match=r"T_imu_cam\[0\]: the upper-left 3x3 block is not a rotation"):
        vkvio.Calibration.from_arrays([[400, 400, 376, 240]], [np.diag([2.0, 1, 1, 1])], [(752, 480)])
    with pytest.raises(vkvio.CalibrationError, match="2 intrinsics, 1 T_imu_cam and 2 resolutions"):
        vkvio.Calibration.from_arrays([[400, 400, 376, 240]] * 2, [np.eye(4)], [(752, 480)] * 2)


def test_errors_are_typed_and_keep_the_library_message(tmp_path, calib):
    with pytest.raises(vkvio.CalibrationError, match="nope.json"):
        vkvio.Calibration.load(tmp_path / "nope.json")
    with pytest.raises(vkvio.DatasetError, match="nowhere"):
        vkvio.open_dataset(tmp_path / "nowhere")
    with pytest.raises(vkvio.ConfigError, match="preset 'huge': expected default or lite"):
        vkvio.Odometry(calib, preset="huge")
    with pytest.raises(vkvio.ConfigError, match="missing.json: no such file"):
        vkvio.Odometry(calib, config=tmp_path / "missing.json")
    for kind in (vkvio.CalibrationError, vkvio.DatasetError, vkvio.ConfigError, vkvio.InputError, vkvio.OrderError,
                 vkvio.PipelineError, vkvio.BatchError):
        assert issubclass(kind, vkvio.Error) and issubclass(kind, ValueError)
    assert issubclass(vkvio.OrderError, vkvio.InputError)


def test_uint8_frames_out_and_in_give_the_same_trajectory(synthetic, calib):
    ds16 = vkvio.open_dataset(synthetic)
    ds8 = vkvio.open_dataset(synthetic, image_dtype="uint8")
    frame8 = ds8[5]
    assert frame8.images[0].dtype == np.uint8 and np.array_equal(frame8.images[0].astype(np.uint16) << 8, ds16[5].images[0])
    a = vkvio.trajectory_array(vkvio.run(ds16, vkvio.Odometry(calib, sync=True), max_frames=15))
    b = vkvio.trajectory_array(vkvio.run(ds8, vkvio.Odometry(calib, sync=True), max_frames=15))
    assert len(a) > 5 and np.array_equal(a, b)
    with pytest.raises(vkvio.InputError, match="image_dtype 'float32'"):
        vkvio.open_dataset(synthetic, image_dtype="float32")


def test_results_as_a_structured_array_and_progress(synthetic, calib):
    calls = []
    results = vkvio.run(vkvio.open_dataset(synthetic), vkvio.Odometry(calib, sync=True), max_frames=12,
                        progress=lambda done, total: calls.append((done, total)))
    assert calls == [(i, 12) for i in range(1, 13)]
    table = vkvio.results_array(results)
    assert table.dtype == vkvio.RESULT_DTYPE and len(table) == 12
    assert list(table["frame_index"]) == list(range(12))
    posed = [r for r in results if r.pose is not None]
    assert table["has_pose"].sum() == len(posed) > 0
    assert np.array_equal(table[table["has_pose"]]["position"], np.array([r.pose.position for r in posed]))
    assert np.isnan(table[~table["has_pose"]]["position"]).all()


def imu(odo, t_ns):
    odo.push_imu(t_ns, [0.0, 0.0, 0.0], [0.0, -9.81, 0.0])


def test_wrong_input_is_a_clear_error_at_the_call(calib):
    odo = vkvio.Odometry(calib, sync=True)
    good = [np.zeros((480, 752), np.uint8)] * 2
    with pytest.raises(vkvio.OrderError, match="frame at t_ns 5 before any IMU sample"):
        odo.push_frames(5, good)
    with pytest.raises(vkvio.InputError, match=r"gyro: expected shape \(3,\), got shape \(2,\)"):
        odo.push_imu(0, [0, 0], [0, 0, 0])
    with pytest.raises(vkvio.InputError, match=r"accel: \[0.0, nan, 0.0\] is not finite"):
        odo.push_imu(0, [0, 0, 0], [0, float("nan"), 0])
    with pytest.raises(vkvio.InputError, match="t_ns: expected an integer timestamp in nanoseconds, got float"):
        odo.push_imu(0.5, [0, 0, 0], [0, 0, 0])
    imu(odo, 1000)
    with pytest.raises(vkvio.OrderError, match="t_ns 999 is not after the previous IMU sample's t_ns 1000 "
                       r"\(going backwards\)"):
        imu(odo, 999)
    with pytest.raises(vkvio.OrderError, match=r"\(the same time\)"):
        imu(odo, 1000)
    imu(odo, 60_000_000)
    odo.push_frames(50_000_000, good)
    with pytest.raises(vkvio.OrderError, match="t_ns 40000000 is not after the previous frame's t_ns 50000000"):
        odo.push_frames(40_000_000, good)
    with pytest.raises(vkvio.InputError, match="1 images but the calibration has 2 cameras"):
        odo.push_frames(70_000_000, good[:1])
    with pytest.raises(vkvio.InputError, match="expected a list of 2-D numpy images, one per camera, got ndarray"):
        odo.push_frames(70_000_000, np.zeros((2, 480, 752), np.uint8))
    with pytest.raises(vkvio.InputError, match=r"images\[1\]: expected a numpy array \(height, width\), got list"):
        odo.push_frames(70_000_000, [good[0], [[0] * 752] * 480])
    with pytest.raises(vkvio.InputError, match=r"images\[0\]: dtype >u2 is not handled.*byte-swapped"):
        odo.push_frames(70_000_000, [np.zeros((480, 752), ">u2"), good[1]])
    with pytest.raises(vkvio.InputError, match=r"images\[0\]: shape \(480, 752, 1\) has a channel axis"):
        odo.push_frames(70_000_000, [np.zeros((480, 752, 1), np.uint8), good[1]])
    buffer = np.zeros(480 * 752 * 2 + 1, np.uint8)
    unaligned = np.frombuffer(buffer.data, dtype=np.uint16, count=480 * 752, offset=1).reshape(480, 752)
    assert not unaligned.flags.aligned
    with pytest.raises(vkvio.InputError, match=r"images\[0\]: the array's elements are not aligned in memory"):
        odo.push_frames(70_000_000, [unaligned, good[1]])
    transposed = np.zeros((752, 480), np.uint8).T  # any strides that are aligned are read
    odo.push_frames(70_000_000, [transposed, good[1]])
    odo.finish()
    with pytest.raises(vkvio.Error, match="push_imu: the odometry is finished"):
        imu(odo, 80_000_000)
    frontend = vkvio.Frontend(calib)
    frontend.process(10, good)
    with pytest.raises(vkvio.OrderError, match="process: t_ns 10 is not after the previous frame's t_ns 10"):
        frontend.process(10, good)
    # The compiled core refuses an unaligned array too, instead of reading it out of bounds.
    raw = vkvio._vkvio.Frontend(calib._impl, None, "cpu", "default")
    with pytest.raises(vkvio.Error, match=r"images\[0\]: the array's elements are not aligned in memory"):
        raw.process(0, [unaligned, good[1]])


def test_strict_false_keeps_the_library_behaviour(calib, capfd):
    odo = vkvio.Odometry(calib, sync=True, strict=False)
    good = [np.zeros((480, 752), np.uint8)] * 2
    odo.push_frames(5, good)  # before any IMU: dropped by the pipeline, not refused
    imu(odo, 1000)
    imu(odo, 900)
    odo.finish()
    statuses = [r.status for r in odo.results()]
    assert statuses == ["dropped_no_imu"]
    assert "(t_ns 900) is not after the previous sample (t_ns 1000): rejected" in capfd.readouterr().err


def test_mypy_accepts_the_stubs_and_the_typed_example(tmp_path):
    example = os.path.join(SOURCE_DIR, "examples", "python", "plot_folder.py")
    result = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--config-file",
                             os.path.join(SOURCE_DIR, "pyproject.toml"), "--cache-dir", str(tmp_path / "cache"),
                             os.path.join(SOURCE_DIR, "python", "vkvio"), example],
                            capture_output=True, text=True, timeout=300,
                            env=dict(os.environ, MYPYPATH=os.path.join(SOURCE_DIR, "python")))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found" in result.stdout
    # mypy really checks: a wrong call in the same setting is an error.
    bad = tmp_path / "bad.py"
    bad.write_text("import vkvio\nvkvio.Odometry(vkvio.Calibration.load('c.json'), sync='yes', frontend=3)\n")
    result = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(tmp_path / "cache"), str(bad)],
                            capture_output=True, text=True, timeout=300,
                            env=dict(os.environ, MYPYPATH=os.path.join(SOURCE_DIR, "python")))
    assert result.returncode == 1 and 'Argument "frontend" to "Odometry" has incompatible type "int"' in result.stdout


def test_the_doc_shows_the_example_that_runs(synthetic, tmp_path):
    example = os.path.join(SOURCE_DIR, "examples", "python", "plot_folder.py")
    code = open(example).read()
    body = code[code.index("def main"):code.index("\n\n\nif __name__")]
    assert body in open(os.path.join(SOURCE_DIR, "docs", "python.md")).read()
    out = tmp_path / "plot.png"
    from conftest import CALIB
    result = subprocess.run([sys.executable, example, str(synthetic), CALIB, "--out", str(out)],
                            capture_output=True, text=True, timeout=300, env=os.environ)
    assert result.returncode == 0, result.stderr
    assert "30 frames" in result.stdout and out.stat().st_size > 10_000
