# SPDX-License-Identifier: BSD-3-Clause
"""`vkvio run --view` as a Foxglove client sees it: the subprotocol, serverInfo, advertise,
subscribe and a decoded nav_msgs/Odometry that is the run's own pose; a client that vanishes
mid-run does not change the run."""
import math
import os
import socket
import time

from conftest import Cdr, FoxgloveClient, SUBPROTOCOL, read_trajectory_csv, run_with_view


def wait_for(viewer, text, timeout_s=60):
    end = time.time() + timeout_s
    while time.time() < end:
        if any(text in line for line in viewer.stderr_lines):
            return
        time.sleep(0.05)
    raise AssertionError(f"'{text}' never came:\n" + "".join(viewer.stderr_lines))


def test_a_foxglove_client_receives_and_decodes_the_runs_pose(app, tmp_path):
    viewer = run_with_view(app, tmp_path / "run", "--sync", "--realtime", "0.5", "--view-linger", "30")
    try:
        client = FoxgloveClient(viewer.port)
        assert client.server_info["op"] == "serverInfo" and client.server_info["name"] == "VkVIO"
        odom = client.channels["/vkvio/odometry"]
        assert (odom["encoding"], odom["schemaName"], odom["schemaEncoding"]) == ("cdr", "nav_msgs/msg/Odometry",
                                                                               "ros2msg")
        assert "geometry_msgs/PoseWithCovariance pose" in odom["schema"]
        client.subscribe("/vkvio/odometry")
        topic, t_ns, payload = client.receive()
        assert topic == "/vkvio/odometry"
        cdr = Cdr(payload)
        stamp, frame = cdr.header()
        child = cdr.string()
        pose = cdr.pose()
        assert (stamp, frame, child) == (t_ns, "world", "imu")
        wait_for(viewer, "serving the final state")  # the run is written
        rows = read_trajectory_csv(tmp_path / "run" / "trajectory.csv")
        px, py, pz, qw, qx, qy, qz = rows[t_ns]
        # The message carries the very doubles the run wrote (the CSV round-trips doubles exactly).
        assert pose == [px, py, pz, qx, qy, qz, qw]
        assert math.isclose(sum(q * q for q in pose[3:]), 1.0, rel_tol=1e-9)
        client.close()
    finally:
        rc, _, err = viewer.stop()
    assert rc == 0, err


def test_a_client_without_the_subprotocol_is_refused(app, tmp_path):
    import websocket
    viewer = run_with_view(app, tmp_path / "run", "--view-linger", "30")
    try:
        try:
            websocket.create_connection(f"ws://127.0.0.1:{viewer.port}/", timeout=10)
            raise AssertionError("a handshake without " + SUBPROTOCOL + " was accepted")
        except websocket.WebSocketBadStatusException as e:
            assert e.status_code == 400
    finally:
        viewer.stop()


def test_a_client_that_disconnects_mid_run_does_not_change_the_run(app, tmp_path):
    viewer = run_with_view(app, tmp_path / "viewed", "--sync", "--realtime", "0.2")
    client = FoxgloveClient(viewer.port)
    client.subscribe(*client.channels)
    for _ in range(3):
        client.receive()
    client.ws.sock.shutdown(socket.SHUT_RDWR)  # gone without a close handshake, mid-run
    client.ws.sock.close()
    rc, out, err = viewer.wait()
    assert rc == 0, err
    assert "wrote" in out
    plain = tmp_path / "plain"
    import subprocess
    from conftest import EUROC, EUROC_CALIB
    subprocess.run([app, "run", EUROC, "--calib", EUROC_CALIB, "--out", plain, "--sync", "--realtime", "0.2"],
                   check=True, capture_output=True)
    viewed = open(tmp_path / "viewed" / "trajectory.csv").read()
    assert viewed.count("\n") >= 5, "the run must give poses for the comparison to mean something"
    assert viewed == open(plain / "trajectory.csv").read()
