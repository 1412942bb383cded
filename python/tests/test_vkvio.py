# SPDX-License-Identifier: BSD-3-Clause
"""The vkvio Python package: calibration, datasets and bags as iterators, the frontend alone, the
pipeline (bit-identical to `vkvio run --sync`), evaluation, input checks and the example script."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import BAG_TOOLS, CALIB, SOURCE_DIR, run_tool

import vkvio


def test_calibration_loads(calib):
    assert calib.num_cameras == 2
    assert calib.resolution == [(752, 480), (752, 480)]
    assert calib.T_imu_cam[0].shape == (4, 4)


def test_calibration_error_names_the_file(tmp_path):
    with pytest.raises(vkvio.Error, match="nope.json"):
        vkvio.Calibration.load(str(tmp_path / "nope.json"))


def test_dataset_is_a_sequence_of_frames_without_copies(synthetic):
    ds = vkvio.open_dataset(synthetic)
    assert len(ds) == 30 and ds.info["num_cameras"] == 2
    frame = ds[3]
    image = frame.images[1]
    assert image.dtype == np.uint16 and image.shape == (480, 752)
    assert not image.flags.owndata  # a view of the decoded C++ image
    frames = list(ds)
    assert [f.index for f in frames] == list(range(30))
    assert np.array_equal(frames[3].images[1], image)
    t, gyro, accel = ds.imu
    assert t.dtype == np.int64 and gyro.shape == (len(t), 3) and accel.shape == (len(t), 3)
    with pytest.raises(IndexError):
        ds[30]


def test_bag_reads_the_same_frames_as_its_folder(synthetic, tmp_path):
    run_tool(sys.executable, os.path.join(BAG_TOOLS, "make_bags.py"), synthetic, "--ros1", tmp_path / "r.bag",
             "--ros2", tmp_path / "r2")
    folder = vkvio.open_dataset(synthetic)
    for path in (tmp_path / "r.bag", tmp_path / "r2"):
        bag = vkvio.open_dataset(path)
        assert bag.info["camera_names"] == ["/cam0/image_raw", "/cam1/image_raw"]
        assert np.array_equal(bag.timestamps_ns, folder.timestamps_ns)
        assert all(np.array_equal(a, b) for a, b in zip(bag[7].images, folder[7].images))
        assert all(np.array_equal(a, b) for a, b in zip(bag.imu, folder.imu))


def test_bag_options_reach_the_reader(synthetic, tmp_path):
    run_tool(sys.executable, os.path.join(BAG_TOOLS, "make_bags.py"), synthetic, "--ros1", tmp_path / "r.bag")
    with pytest.raises(vkvio.Error, match="topic /nope is not in the bag; topics in the bag: /cam0/image_raw"):
        vkvio.open_dataset(tmp_path / "r.bag", topics=["/nope"])
    bag_time = vkvio.open_dataset(tmp_path / "r.bag", stamps="bag")
    assert bag_time.timestamps_ns[0] == vkvio.open_dataset(synthetic).timestamps_ns[0] + 1_000_000


def test_frontend_returns_keypoints_as_arrays(synthetic, calib):
    ds = vkvio.open_dataset(synthetic)
    fe = vkvio.Frontend(calib, kind="cpu")
    first = fe.process(ds[0].t_ns, ds[0].images)
    second = fe.process(ds[1].t_ns, ds[1].images)
    assert len(first) == 2
    ids, xy = first[0]["ids"], first[0]["xy"]
    assert ids.dtype == np.uint64 and xy.shape == (len(ids), 2) and len(ids) > 50
    assert np.all((xy[:, 0] >= 0) & (xy[:, 0] < 752) & (xy[:, 1] >= 0) & (xy[:, 1] < 480))
    tracked = np.intersect1d(ids, second[0]["ids"])
    assert len(tracked) > len(ids) // 2  # the texture moves 2 px per frame: most points are tracked
    assert fe.last_times_ms["total"] > 0


def test_uint8_and_uint16_input_are_the_same(synthetic, calib):
    ds = vkvio.open_dataset(synthetic)
    images16 = ds[0].images
    images8 = [(im >> 8).astype(np.uint8) for im in images16]
    a = vkvio.Frontend(calib).process(ds[0].t_ns, images16)
    b = vkvio.Frontend(calib).process(ds[0].t_ns, images8)
    assert np.array_equal(a[0]["xy"], b[0]["xy"]) and np.array_equal(a[1]["ids"], b[1]["ids"])
    # Non-contiguous arrays are read through their strides.
    wide = np.zeros((480, 752 * 2), dtype=np.uint8)
    wide[:, ::2] = images8[0]
    c = vkvio.Frontend(calib).process(ds[0].t_ns, [wide[:, ::2], images8[1]])
    assert np.array_equal(a[0]["xy"], c[0]["xy"])


def test_bad_images_are_refused(calib):
    odo = vkvio.Odometry(calib, sync=True)
    odo.push_imu(0, [0, 0, 0], [0, -9.81, 0])
    with pytest.raises(vkvio.InputError, match=r"images\[0\]: dtype float32 is not handled"):
        odo.push_frames(1, [np.zeros((480, 752), np.float32), np.zeros((480, 752), np.uint8)])
    with pytest.raises(vkvio.InputError, match=r"images\[1\]: shape \(480, 752, 3\) is a 3-channel image"):
        odo.push_frames(1, [np.zeros((480, 752), np.uint8), np.zeros((480, 752, 3), np.uint8)])
    for sync in (True, False):  # checked at the call, threaded or not
        odo = vkvio.Odometry(calib, sync=sync)
        odo.push_imu(0, [0, 0, 0], [0, -9.81, 0])
        odo.push_imu(100_000_000, [0, 0, 0], [0, -9.81, 0])
        with pytest.raises(vkvio.InputError, match=r"images\[0\]: shape \(100, 100\) \(height, width\) but the "
                           r"calibration's resolution is 752x480"):
            odo.push_frames(50_000_000, [np.zeros((100, 100), np.uint8)] * 2)
        odo.finish()
    # The compiled core still checks on its own (a caller of vkvio._vkvio, or strict=False).
    raw = vkvio._vkvio.Odometry(calib._impl, None, "cpu", False, "default", None)
    raw.push_imu(0, [0, 0, 0], [0, -9.81, 0])
    raw.push_imu(100_000_000, [0, 0, 0], [0, -9.81, 0])
    with pytest.raises(vkvio.Error, match="camera 0 image is 100x100 but the calibration's resolution is 752x480"):
        raw.push_frames(50_000_000, [np.zeros((100, 100), np.uint8)] * 2)
        raw.finish()


def read_csv_trajectory(path):
    with open(path) as f:
        return [[float(v) for v in row] for row in csv.reader(f) if row and not row[0].startswith("#")]


def test_sync_pipeline_matches_the_command_line_bit_for_bit(synthetic, calib, tmp_path):
    app = os.environ.get("VKVIO_APP")
    if not app:
        pytest.fail("VKVIO_APP must name the vkvio binary (ctest sets it)")
    run_tool(app, "run", synthetic, "--calib", CALIB, "--frontend", "cpu", "--sync", "--out", tmp_path / "cli")
    cli = read_csv_trajectory(tmp_path / "cli" / "trajectory.csv")
    results = vkvio.run(vkvio.open_dataset(synthetic), vkvio.Odometry(calib, frontend="cpu", sync=True))
    assert len(results) == 30
    est = vkvio.trajectory_array(results)
    assert len(est) == len(cli) > 20
    assert est.tolist() == cli  # exact doubles, timestamps below 2^53 are exact too


def test_threaded_pipeline_calls_back_for_every_frame(synthetic, calib):
    seen = []
    odo = vkvio.Odometry(calib, frontend="cpu", on_result=seen.append)
    results = vkvio.run(vkvio.open_dataset(synthetic), odo)
    assert results == []  # all went to the callback
    assert [r.frame_index for r in seen] == list(range(30))
    assert sum(r.pose is not None for r in seen) > 20
    assert seen[-1].pose.T_world_imu.shape == (4, 4)


def test_covariance_and_landmarks_come_when_asked_and_leave_the_poses_unchanged(synthetic, calib):
    ds = vkvio.open_dataset(synthetic)
    plain = vkvio.run(ds, vkvio.Odometry(calib, sync=True))
    full = vkvio.run(ds, vkvio.Odometry(calib, sync=True, covariance=True, landmarks=True))
    assert vkvio.trajectory_array(full).tolist() == vkvio.trajectory_array(plain).tolist()
    posed = [r.pose for r in plain if r.pose is not None]
    assert len(posed) > 20 and all(p.covariance is None and p.landmarks_world is None for p in posed)
    # The first frame or two after initialisation have no covariance yet (rotation not determined).
    with_covariance = [r.pose for r in full if r.pose is not None and r.pose.covariance is not None]
    assert len(with_covariance) >= len(posed) - 3
    for pose in with_covariance:
        c = pose.covariance
        assert c.shape == (15, 15) and c.dtype == np.float64 and np.isfinite(c).all()
        assert np.array_equal(c, c.T)
        eigenvalues = np.linalg.eigvalsh(c)
        assert eigenvalues.min() > 0 and np.all(np.diag(c) > 0)
        assert np.sqrt(np.diag(c)[:3]).max() < 0.1  # position std (m): millimetres on this short run
    last = full[-1].pose
    landmarks = last.landmarks_world
    assert landmarks.shape[1] == 3 and landmarks.dtype == np.float64 and np.isfinite(landmarks).all()
    assert 0.9 * last.num_landmarks <= len(landmarks) <= last.num_landmarks
    # The synthetic texture is a plane 3.33 m in front of the cameras: the points lie on it (3.8 m
    # from the IMU on average along the oblique rays), not at the origin or far away.
    distance = np.linalg.norm(landmarks - last.position, axis=1)
    assert 3.0 < np.median(distance) < 5.0


def test_evaluate_aligns_and_measures():
    t = np.arange(20) * 50_000_000 + 1_000_000_000
    gt = np.zeros((20, 8))
    gt[:, 0] = t
    gt[:, 1] = np.linspace(0, 2, 20)
    gt[:, 2] = np.sin(np.linspace(0, 3, 20))
    gt[:, 4] = 1.0
    est = gt.copy()
    est[:, 1:4] += [0.5, -0.2, 0.1]  # a rigid offset: SE(3) alignment removes it
    aligned = vkvio.evaluate(est, gt)
    assert aligned["ate_rmse_m"] < 1e-9 and aligned["rte_rmse_m"] < 1e-9
    raw = vkvio.evaluate(est, gt, align="none")
    assert raw["ate_rmse_m"] == pytest.approx(np.sqrt(0.25 + 0.04 + 0.01))
    with pytest.raises(vkvio.Error, match="N x 8"):
        vkvio.evaluate(np.zeros((3, 7)), gt)


def test_example_script_plots_the_trajectory(synthetic, tmp_path):
    script = os.path.join(SOURCE_DIR, "examples", "python", "run_sequence.py")
    out = tmp_path / "traj.png"
    result = subprocess.run([sys.executable, script, str(synthetic), "--calib", CALIB, "--sync", "--out", str(out)],
                            capture_output=True, text=True, timeout=300, env=os.environ)
    assert result.returncode == 0, result.stderr
    assert "30 frames" in result.stdout and out.stat().st_size > 10_000


def test_jpeg_compressed_images_decode_as_libjpeg_does(synthetic, tmp_path):
    import io

    from PIL import Image
    run_tool(sys.executable, os.path.join(BAG_TOOLS, "make_bags.py"), synthetic, "--ros2", tmp_path / "j",
             "--images", "jpeg")
    bag = vkvio.open_dataset(tmp_path / "j")
    folder = vkvio.open_dataset(synthetic)
    frame = bag[4]
    png = os.path.join(synthetic, "mav0", "cam1", "data", f"{frame.t_ns}.png")
    encoded = io.BytesIO()
    Image.open(png).convert("L").save(encoded, format="JPEG", quality=95)
    expected = np.array(Image.open(io.BytesIO(encoded.getvalue()))).astype(np.uint16) << 8
    assert np.array_equal(frame.images[1], expected)
    assert not np.array_equal(frame.images[1], folder[4].images[1])  # lossy: really the JPEG path


def test_vulkan_frontend_matches_the_cpu_one(synthetic, calib):
    if not os.environ.get("VK_DRIVER_FILES"):
        pytest.skip("VK_DRIVER_FILES not set (ctest pins lavapipe)")
    ds = vkvio.open_dataset(synthetic)
    cpu, gpu = vkvio.Frontend(calib, kind="cpu"), vkvio.Frontend(calib, kind="vulkan")
    assert gpu.name == "vulkan"
    for i in range(2):
        a, b = cpu.process(ds[i].t_ns, ds[i].images), gpu.process(ds[i].t_ns, ds[i].images)
        assert np.array_equal(a[0]["ids"], b[0]["ids"])  # detection is integer: the same points
        assert np.abs(a[0]["xy"] - b[0]["xy"]).max() < 1e-3  # KLT is float: the same to rounding
    odometry = vkvio.Odometry(calib, frontend="vulkan", sync=True)
    assert sum(r.pose is not None for r in vkvio.run(ds, odometry, max_frames=10)) == 10
