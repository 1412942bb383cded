# SPDX-License-Identifier: BSD-3-Clause
"""The viewer's faults: a port in use (one line naming it, nothing written) and a corrupt or
truncated MCAP given to `vkvio view`."""
import os
import socket
import subprocess

from conftest import EUROC, EUROC_CALIB, FoxgloveClient, Viewer


def busy_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(("127.0.0.1", 0))
    s.listen(1)
    return s, s.getsockname()[1]


def test_a_port_in_use_is_one_line_naming_it(app, tmp_path):
    done = tmp_path / "done"
    subprocess.run([app, "run", EUROC, "--calib", EUROC_CALIB, "--out", done], check=True, capture_output=True)
    holder, port = busy_port()
    with holder:
        run = subprocess.run([app, "run", EUROC, "--calib", EUROC_CALIB, "--out", tmp_path / "run", "--view", str(port)],
                             capture_output=True, text=True, timeout=60)
        view = subprocess.run([app, "view", done, "--port", str(port)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 1, run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and f"port {port}" in lines[0] and "in use" in lines[0], run.stderr
    assert not (tmp_path / "run").exists(), "nothing may be written when the viewer cannot start"
    assert view.returncode == 1 and f"port {port}" in view.stderr, view.stderr


def test_bad_view_options_are_named(app, tmp_path):
    bad = subprocess.run([app, "run", EUROC, "--calib", EUROC_CALIB, "--out", tmp_path / "run", "--view", "http"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 1 and "--view http: expected a TCP port" in bad.stderr, bad.stderr
    missing = subprocess.run([app, "view", tmp_path / "nothing"], capture_output=True, text=True, timeout=60)
    assert missing.returncode == 1 and "no such run directory or MCAP file" in missing.stderr


def exported(app, tmp_path):
    mcap = tmp_path / "run.mcap"
    subprocess.run([app, "run", EUROC, "--calib", EUROC_CALIB, "--out", tmp_path / "run", "--export", "mcap", mcap],
                   check=True, capture_output=True, timeout=120)
    return mcap


def test_a_file_that_is_not_mcap_is_an_error_naming_it(app, tmp_path):
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"this is not an mcap file at all" * 10)
    result = subprocess.run([app, "view", junk, "--port", "0", "--once"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 1, result.stderr
    assert str(junk) in result.stderr and "viewer: http" not in result.stderr


def test_an_mcap_cut_inside_its_only_chunk_is_an_error_naming_where(app, tmp_path):
    mcap = exported(app, tmp_path)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])  # inside its one chunk
    result = subprocess.run([app, "view", cut, "--port", "0", "--once"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 1, result.stderr
    assert f"{cut}: no message to replay" in result.stderr and "at byte" in result.stderr, result.stderr


def test_a_truncated_mcap_replays_what_comes_before_the_damage(app, tmp_path):
    recording = tmp_path / "recording.mcap"  # raw images: several 4 MiB chunks
    subprocess.run([app, "convert", EUROC, recording, "--compression", "none"], check=True, capture_output=True)
    data = recording.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 2 // 3])
    viewer = Viewer([app, "view", cut, "--port", "0", "--rate", "0", "--once"])
    rc, _, err = viewer.wait()
    assert rc == 0, err
    warning = [line for line in err.splitlines() if line.startswith("warning:")]
    assert len(warning) == 1 and str(cut) in warning[0] and "replaying the" in warning[0], err
    assert "on 3 topics" in err, err  # cam0, cam1, imu0


def test_a_run_directory_replays_its_trajectory(app, tmp_path):
    exported(app, tmp_path)
    viewer = Viewer([app, "view", tmp_path / "run", "--port", "0", "--rate", "0"])
    client = FoxgloveClient(viewer.port)
    client.subscribe("/vkvio/path")
    topic, _, payload = client.receive()
    assert topic == "/vkvio/path" and len(payload) > 100
    client.close()
    rc, _, err = viewer.stop()
    assert rc == 143, err  # ended by SIGTERM, after serving
