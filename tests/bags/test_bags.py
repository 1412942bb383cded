# SPDX-License-Identifier: BSD-3-Clause
"""ROS bags as datasets: the same trajectory as the folder they were made from (bit for bit with
--sync), conversion back to the ASL layout, and a clear message for every kind of bad bag."""
import os
import re
import shutil
import sqlite3

import pytest
from conftest import CALIB, EUROC_CALIB, SOURCE_DIR, make_bags, run_tool


def trajectory(app, dataset, out, *extra, calib=CALIB):
    run_tool(app, "run", dataset, "--calib", calib, "--frontend", "cpu", "--sync", "--out", out, *extra)
    with open(os.path.join(out, "trajectory.csv"), "rb") as f:
        return f.read()


@pytest.fixture(scope="session")
def folder_trajectory(app, synthetic, tmp_path_factory):
    data = trajectory(app, synthetic, tmp_path_factory.mktemp("run_folder"))
    assert data.count(b"\n") == 31, "the synthetic sequence must give poses for the comparison to mean something"
    return data


@pytest.mark.parametrize("kind,extra", [
    ("ros1", []),
    ("ros1", ["--compression", "bz2"]),
    ("ros1", ["--compression", "lz4", "--images", "png"]),
    ("ros2", []),
    ("ros2", ["--images", "png"]),
])
def test_bag_gives_the_folder_trajectory_bit_for_bit(app, synthetic, folder_trajectory, tmp_path, kind, extra):
    bag = tmp_path / ("rec.bag" if kind == "ros1" else "rec")
    make_bags(synthetic, *extra, **{kind: bag})
    assert trajectory(app, bag, tmp_path / "run") == folder_trajectory


def test_real_euroc_bags_give_the_folder_trajectory(app, tmp_path):
    euroc = os.path.join(SOURCE_DIR, "data", "euroc_v101_frames")  # 12 real frames (data/README.md)
    make_bags(euroc, ros1=tmp_path / "v101.bag", ros2=tmp_path / "v101")
    folder = trajectory(app, euroc, tmp_path / "run_folder", calib=EUROC_CALIB)
    assert folder.count(b"\n") == 13, "a header and a pose per frame"
    assert trajectory(app, tmp_path / "v101.bag", tmp_path / "run_ros1", calib=EUROC_CALIB) == folder
    assert trajectory(app, tmp_path / "v101", tmp_path / "run_ros2", calib=EUROC_CALIB) == folder


def test_convert_writes_a_folder_that_runs_the_same(app, synthetic_ros1, folder_trajectory, tmp_path):
    out = tmp_path / "converted"
    result = run_tool(app, "convert", synthetic_ros1, out)
    assert "30 frames x 2 cameras, 360 IMU samples" in result.stdout
    assert len(os.listdir(out / "mav0" / "cam1" / "data")) == 30
    assert trajectory(app, out, tmp_path / "run") == folder_trajectory
    again = run_tool(app, "convert", synthetic_ros1, out, check=False)
    assert again.returncode != 0 and "already exists" in again.stderr


def test_info_names_topics_and_counts(app, synthetic_ros1):
    out = run_tool(app, "info", synthetic_ros1).stdout
    assert re.search(r"format\s+ros1-bag", out)
    assert "/cam0/image_raw 752x480" in out and "/cam1/image_raw 752x480" in out
    assert re.search(r"frames\s+30 ", out)
    assert "samples" in out and "/imu0" in out


def test_stamps_bag_uses_receive_times(app, synthetic_ros1):
    header = run_tool(app, "info", synthetic_ros1).stdout
    bag = run_tool(app, "info", synthetic_ros1, "--stamps", "bag").stdout
    first = lambda text: int(re.search(r"span\s+(\d+) \.\.", text).group(1))
    assert first(bag) - first(header) == 1_000_000  # make_bags' receive delay


def test_topics_order_the_cameras(app, synthetic_ros1):
    out = run_tool(app, "info", synthetic_ros1, "--topics", "/cam1/image_raw,/cam0/image_raw,/imu0").stdout
    assert out.index("/cam1/image_raw 752") < out.index("/cam0/image_raw 752")


# ---- bad bags --------------------------------------------------------------------------------
def expect_error(app, *args):
    result = run_tool(app, *args, check=False)
    assert result.returncode == 1, result.stdout + result.stderr
    assert "error: " in result.stderr
    return result.stderr


def test_truncated_ros1_bag_reads_what_is_there(app, synthetic_ros1, tmp_path):
    cut = tmp_path / "cut.bag"
    data = open(synthetic_ros1, "rb").read()
    cut.write_bytes(data[: len(data) * 6 // 10])
    result = run_tool(app, "info", cut)
    frames = int(re.search(r"frames\s+(\d+) ", result.stdout).group(1))
    assert 5 < frames < 30
    assert re.search(r"cut\.bag: chunk at byte \d+, record at chunk offset \d+: file ends inside it", result.stdout)
    assert "warning: " in result.stderr and "using the messages before it" in result.stderr
    run_tool(app, "run", cut, "--calib", CALIB, "--frontend", "cpu", "--sync", "--out", tmp_path / "run")


def test_corrupt_ros1_record_stops_there(app, synthetic_ros1, tmp_path):
    data = bytearray(open(synthetic_ros1, "rb").read())
    chunks = [m.start() for m in re.finditer(rb"op=\x05", bytes(data))]
    assert len(chunks) > 4
    data[chunks[3] + 3] = 0x09  # the fourth chunk's op becomes one that format 2.0 does not have
    bad = tmp_path / "bad.bag"
    bad.write_bytes(bytes(data))
    out = run_tool(app, "info", bad).stdout
    assert re.search(r"bad\.bag: unknown record op 0x09 at byte \d+ \(corrupt\?\)", out)
    assert 0 < int(re.search(r"frames\s+(\d+) ", out).group(1)) < 30


def test_not_a_bag(app, tmp_path):
    fake = tmp_path / "fake.bag"
    fake.write_text("hello")
    assert "fake.bag: not a ROS 1 bag of format 2.0" in expect_error(app, "info", fake)


def test_truncated_ros2_database_is_named(app, synthetic, tmp_path):
    make_bags(synthetic, ros2=tmp_path / "rec")
    db = tmp_path / "rec" / "rec_0.db3"
    data = open(db, "rb").read()
    db.write_bytes(data[: len(data) // 2])
    # SQLite cannot read a cut database at all: its schema pages are anywhere in the file.
    err = expect_error(app, "info", tmp_path / "rec")
    assert re.search(r"rec_0\.db3: cannot query it \(SELECT .*\): database disk image is malformed \(a damaged file", err)


def test_corrupt_ros2_message_is_skipped_and_reported(app, synthetic, tmp_path):
    make_bags(synthetic, ros2=tmp_path / "rec")
    db = sqlite3.connect(tmp_path / "rec" / "rec_0.db3")
    db.execute("UPDATE messages SET data = substr(data, 1, 30) WHERE id = "
               "(SELECT id FROM messages WHERE topic_id = 3 ORDER BY id LIMIT 1 OFFSET 4)")
    db.commit()
    db.close()
    result = run_tool(app, "info", tmp_path / "rec")
    assert re.search(r"frames\s+29 ", result.stdout)
    assert re.search(r"/cam1/image_raw: 1 messages could not be decoded and were skipped \(first: .*rec: "
                     r"/cam1/image_raw message at bag time \d+ ns: message ends early: width needs 4 bytes at offset 28 of 30",
                     result.stdout)
    assert "/cam0/image_raw: 1 of 30 images unmatched" in result.stdout


def test_no_imu_topic(app, synthetic, tmp_path):
    make_bags(synthetic, "--no-imu", ros1=tmp_path / "noimu.bag")
    err = expect_error(app, "info", tmp_path / "noimu.bag")
    assert "noimu.bag: no sensor_msgs/Imu topic; topics in the bag: /cam0/image_raw (sensor_msgs/Image)" in err


def test_unhandled_encoding(app, synthetic, tmp_path):
    make_bags(synthetic, "--encoding", "bayer_rggb8", ros2=tmp_path / "bayer")
    err = expect_error(app, "info", tmp_path / "bayer")
    assert "topic /cam0/image_raw has image encoding 'bayer_rggb8', which is not handled (handled: mono8" in err


def test_missing_topic_lists_the_topics(app, synthetic_ros1):
    err = expect_error(app, "info", synthetic_ros1, "--topics", "/imu0,/cam0/image_raw,/cam2/image_raw")
    assert ("topic /cam2/image_raw is not in the bag; topics in the bag: /cam0/image_raw (sensor_msgs/Image), "
            "/cam1/image_raw (sensor_msgs/Image), /imu0 (sensor_msgs/Imu)") in err


def test_image_size_not_matching_calibration(app, synthetic_ros1, tmp_path):
    tumvi = os.path.join(os.path.dirname(EUROC_CALIB), "basalt_tumvi_512_ds_calib.json")
    err = expect_error(app, "info", synthetic_ros1, "--calib", tumvi)
    assert "rec.bag: image of camera 0 (/cam0/image_raw) is 752x480 but calibration" in err
    assert "has resolution 512x512" in err
    err = expect_error(app, "run", synthetic_ros1, "--calib", tumvi, "--sync", "--out", tmp_path / "run")
    assert "752x480" in err and "512x512" in err


def test_unmatched_images_are_counted(app, synthetic, tmp_path):
    make_bags(synthetic, "--drop-cam1-every", "5", ros1=tmp_path / "gaps.bag")
    result = run_tool(app, "info", tmp_path / "gaps.bag")
    assert re.search(r"frames\s+24 ", result.stdout)
    assert "/cam0/image_raw: 6 of 30 images unmatched" in result.stdout
    assert "/cam0/image_raw: 6 of 30 images unmatched" in result.stderr
    # The cameras' stamps are equal here: a tolerance of 0 pairs the same images.
    exact = run_tool(app, "info", tmp_path / "gaps.bag", "--pair-tolerance-ms", "0").stdout
    assert re.search(r"frames\s+24 ", exact)
    # Offset cam1 by 3 ms: the default 5 ms still pairs it, 2 ms pairs nothing.
    make_bags(synthetic, "--cam1-offset-ns", "3000000", ros2=tmp_path / "offset")
    assert re.search(r"frames\s+30 ", run_tool(app, "info", tmp_path / "offset").stdout)
    err = expect_error(app, "info", tmp_path / "offset", "--pair-tolerance-ms", "2")
    assert "no frame set with an image of every camera (/cam0/image_raw, /cam1/image_raw) within 2.000 ms" in err


def test_repeated_stamps_are_dropped_and_reported(app, synthetic, tmp_path):
    make_bags(synthetic, ros2=tmp_path / "dup")
    db = sqlite3.connect(tmp_path / "dup" / "dup_0.db3")
    db.execute("INSERT INTO messages (topic_id, timestamp, data) SELECT topic_id, timestamp, data FROM messages "
               "WHERE topic_id = 1 ORDER BY id LIMIT 3")  # three IMU samples recorded twice
    db.execute("INSERT INTO messages (topic_id, timestamp, data) SELECT topic_id, timestamp, data FROM messages "
               "WHERE topic_id = 2 ORDER BY id LIMIT 1")  # one cam0 image twice
    db.commit()
    db.close()
    out = run_tool(app, "info", tmp_path / "dup").stdout
    assert "/imu0: 3 samples with a repeated stamp dropped" in out
    assert "360 samples" in out
    assert "/cam0/image_raw: 1 of 31 images unmatched" in out
    assert re.search(r"frames\s+30 ", out)


# ---- MCAP (written by `vkvio convert ... FILE.mcap`, our own writer) -------------------------------
@pytest.fixture(scope="session")
def synthetic_mcap(app, synthetic, tmp_path_factory):
    path = tmp_path_factory.mktemp("mcap") / "rec.mcap"
    out = run_tool(app, "convert", synthetic, path).stdout
    assert "30 frames x 2 cameras, 360 IMU samples" in out
    return path


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_mcap_gives_the_folder_trajectory_bit_for_bit(app, synthetic, folder_trajectory, tmp_path, compression):
    mcap = tmp_path / "rec.mcap"
    run_tool(app, "convert", synthetic, mcap, "--compression", compression)
    assert open(mcap, "rb").read(8) == b"\x89MCAP0\r\n"
    assert trajectory(app, mcap, tmp_path / "run") == folder_trajectory


def test_rosbag2_folder_with_mcap_storage_and_a_converted_ros2_bag(app, synthetic, synthetic_mcap, folder_trajectory,
                                                                    tmp_path):
    folder = tmp_path / "rec"
    folder.mkdir()
    shutil.copy(synthetic_mcap, folder / "rec_0.mcap")
    (folder / "metadata.yaml").write_text(
        "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n  relative_file_paths:\n"
        "    - rec_0.mcap\n")
    out = run_tool(app, "info", folder).stdout
    assert "/cam0/image_raw 752x480" in out and re.search(r"frames\s+30 ", out)
    assert trajectory(app, folder, tmp_path / "run_folder") == folder_trajectory
    # A sqlite3 bag (python-written CDR) converted to MCAP runs the same too.
    make_bags(synthetic, ros2=tmp_path / "sqlite")
    run_tool(app, "convert", tmp_path / "sqlite", tmp_path / "from_sqlite.mcap")
    assert trajectory(app, tmp_path / "from_sqlite.mcap", tmp_path / "run_sqlite") == folder_trajectory


def test_truncated_mcap_reads_what_is_there(app, synthetic, tmp_path):
    mcap = tmp_path / "plain.mcap"
    run_tool(app, "convert", synthetic, mcap, "--compression", "none")
    data = open(mcap, "rb").read()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 6 // 10])
    result = run_tool(app, "info", cut)
    frames = int(re.search(r"frames\s+(\d+) ", result.stdout).group(1))
    assert 5 < frames < 30
    # A plain chunk cut off is read up to its last whole message.
    assert re.search(r"cut\.mcap: Chunk at byte \d+, record at chunk offset \d+: file ends inside it \(cut off\?\)",
                     result.stdout), result.stdout
    assert "warning: " in result.stderr and "using the messages before it" in result.stderr
    run_tool(app, "run", cut, "--calib", CALIB, "--frontend", "cpu", "--sync", "--out", tmp_path / "run")


def test_corrupt_mcap_chunk_stops_there(app, synthetic_mcap, tmp_path):
    data = bytearray(open(synthetic_mcap, "rb").read())
    data[len(data) // 2] ^= 0xFF  # inside a zstd chunk of the data section
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(bytes(data))
    out = run_tool(app, "info", bad).stdout
    assert re.search(r"bad\.mcap: Chunk at byte \d+: (zstd chunk does not decompress|uncompressed_crc does not match)",
                     out), out
    assert 0 < int(re.search(r"frames\s+(\d+) ", out).group(1)) < 30


def test_mcap_written_by_an_independent_writer_is_read(app, tmp_path):
    # fuzz/make_mcap_seeds.py writes MCAP from the specification without our writer: plain and
    # zstd chunks, messages outside chunks, a file cut inside its chunk.
    import subprocess
    import sys
    subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "fuzz", "make_mcap_seeds.py"), str(tmp_path)], check=True)
    for name in ("plain_chunk", "zstd_chunk", "unchunked"):
        out = run_tool(app, "info", tmp_path / f"{name}.mcap").stdout
        assert re.search(r"frames\s+3 ", out) and "3 samples" in out, name
    result = run_tool(app, "info", tmp_path / "cut_in_chunk.mcap")
    assert re.search(r"frames\s+2 ", result.stdout)
    assert "cut_in_chunk.mcap: Chunk at byte 226, record at chunk offset 888: file ends inside it" in result.stderr


def test_not_an_mcap_file(app, tmp_path):
    fake = tmp_path / "fake.mcap"
    fake.write_text("hello")
    assert "fake.mcap: not an MCAP file" in expect_error(app, "info", fake)
    folder = tmp_path / "compressed"
    folder.mkdir()
    (folder / "metadata.yaml").write_text(
        "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n  compression_format: zstd\n"
        "  relative_file_paths:\n    - rec_0.mcap.zstd\n")
    assert "compression_format 'zstd': compressed ROS 2 bags are not supported" in expect_error(app, "info", folder)


def test_run_export_mcap_changes_no_pose_and_holds_every_channel(app, synthetic, folder_trajectory, tmp_path):
    export = tmp_path / "run.mcap"
    traj = trajectory(app, synthetic, tmp_path / "run", "--export", "mcap", export, "--covariance")
    assert traj == folder_trajectory, "exporting (landmarks, covariance) must not change the estimate"
    data = open(export, "rb").read()
    assert data[:8] == b"\x89MCAP0\r\n" and data[-8:] == b"\x89MCAP0\r\n"
    for topic, schema in [(b"/vkvio/odometry", b"nav_msgs/msg/Odometry"), (b"/tf", b"tf2_msgs/msg/TFMessage"),
                          (b"/vkvio/path", b"nav_msgs/msg/Path"), (b"/vkvio/landmarks", b"sensor_msgs/msg/PointCloud2"),
                          (b"/vkvio/cam0/tracks/compressed", b"sensor_msgs/msg/CompressedImage"),
                          (b"/vkvio/timing/backend_ms", b"std_msgs/msg/Float64")]:
        assert topic in data and schema in data, topic
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")], "no temporary left behind"
    err = expect_error(app, "run", synthetic, "--calib", CALIB, "--sync", "--out", tmp_path / "run2",
                       "--export", "mcap", tmp_path / "missing_dir" / "x.mcap")
    assert "x.mcap: cannot create" in err
    err = expect_error(app, "run", synthetic, "--calib", CALIB, "--sync", "--out", tmp_path / "run3",
                       "--export", "mcap", export)
    assert "run.mcap already exists (--overwrite replaces it)" in err
    err = expect_error(app, "run", synthetic, "--calib", CALIB, "--sync", "--out", tmp_path / "run4",
                       "--export", "rosbag", export)
    assert "--export rosbag" in err and "expected --export mcap FILE" in err


def test_several_imu_topics_need_topics(app, synthetic, tmp_path):
    make_bags(synthetic, ros2=tmp_path / "two")
    db = sqlite3.connect(tmp_path / "two" / "two_0.db3")
    db.execute("INSERT INTO topics VALUES (9, '/imu1', 'sensor_msgs/msg/Imu', 'cdr', '')")
    db.execute("INSERT INTO messages (topic_id, timestamp, data) SELECT 9, timestamp, data FROM messages WHERE topic_id = 1")
    db.commit()
    db.close()
    assert "2 IMU topics (/imu0, /imu1, …): give the one to use with --topics" in expect_error(app, "info", tmp_path / "two")
    out = run_tool(app, "info", tmp_path / "two", "--topics", "/imu1,/cam0/image_raw,/cam1/image_raw").stdout
    assert "/imu1" in out


def test_randomly_damaged_bags_never_crash(app, synthetic_ros1, tmp_path):
    import random
    rng = random.Random(2026)
    data = open(synthetic_ros1, "rb").read()
    for trial in range(20):
        damaged = bytearray(data)
        # Mostly in the first chunks, where the record headers and message headers are parsed.
        for _ in range(8):
            damaged[rng.randrange(min(len(damaged), 3_000_000))] = rng.randrange(256)
        bag = tmp_path / f"damaged{trial}.bag"
        bag.write_bytes(bytes(damaged))
        result = run_tool(app, "info", bag, check=False, timeout=120)
        assert result.returncode in (0, 1), f"trial {trial}: exit {result.returncode}\n{result.stderr[-500:]}"
        if result.returncode == 1:
            assert result.stderr.startswith("error: ") or "\nerror: " in result.stderr
        bag.unlink()


def test_opening_shows_progress_on_a_terminal(app, synthetic_ros1):
    import pty
    import subprocess
    leader, follower = pty.openpty()
    with open(os.devnull, "w") as null:
        proc = subprocess.run([app, "info", str(synthetic_ros1)], stdout=null, stderr=follower, timeout=120)
    os.close(follower)
    text = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:
            break
        if not chunk:
            break
        text += chunk
    os.close(leader)
    assert proc.returncode == 0
    assert b"rec.bag: reading 100%" in text
    # Not a terminal: no progress text in captured stderr.
    assert "reading" not in run_tool(app, "info", synthetic_ros1).stderr


# Issue 24: every command takes bags, and bag misuse gets a message naming the option and what the
# path is (on 9cb03b6: an option silently ignored, a topic used twice, "dataset folder not found").

def test_a_topic_given_twice_is_refused(app, synthetic_ros1):
    err = expect_error(app, "info", synthetic_ros1, "--topics", "/imu0,/cam0/image_raw,/cam0/image_raw")
    assert "--topics names /cam0/image_raw twice" in err
    err = expect_error(app, "info", synthetic_ros1, "--topics", "/imu0,/imu0,/cam0/image_raw")
    assert "--topics names /imu0 twice" in err


def test_a_format_that_does_not_fit_the_bag_is_refused(app, synthetic, synthetic_ros1, tmp_path):
    make_bags(synthetic, ros2=tmp_path / "rec2")
    err = expect_error(app, "info", tmp_path / "rec2", "--format", "ros1-bag")
    assert "rec2: --format ros1-bag, but this is a ROS 2 bag folder (metadata.yaml) (give --format ros2-bag" in err
    err = expect_error(app, "info", synthetic_ros1, "--format", "euroc")
    assert "rec.bag: --format euroc reads a dataset folder, but this is a ROS 1 bag file" in err
    err = expect_error(app, "info", synthetic_ros1, "--format", "ros2-bag")
    assert "--format ros2-bag, but this is a ROS 1 bag file (give --format ros1-bag" in err


def test_bag_options_for_a_folder_are_refused(app, synthetic):
    err = expect_error(app, "info", synthetic, "--topics", "/imu0,/cam0/image_raw")
    assert "--topics selects the topics of a ROS bag, but this is a dataset folder" in err
    err = expect_error(app, "info", synthetic, "--stamps", "bag")
    assert "--stamps bag picks a ROS bag's receive times, but this is a dataset folder" in err


def test_header_stamps_going_backwards_are_named(app, synthetic, tmp_path):
    make_bags(synthetic, ros2=tmp_path / "rec")
    db = sqlite3.connect(tmp_path / "rec" / "rec_0.db3")
    rows = db.execute("SELECT id, data FROM messages WHERE topic_id = 1 ORDER BY id LIMIT 2 OFFSET 10").fetchall()
    (a, data_a), (b, data_b) = rows
    db.execute("UPDATE messages SET data = ? WHERE id = ?", (data_b, a))
    db.execute("UPDATE messages SET data = ? WHERE id = ?", (data_a, b))
    db.commit()
    db.close()
    err = expect_error(app, "info", tmp_path / "rec")
    assert re.search(r"rec: /imu0 goes back in time at its message 11: stamp \d+ ns is 0\.\d+ s before an earlier "
                     r"one's \(\d+ ns\); a sensor clock that jumped\? --stamps bag uses", err), err


def test_track_and_bench_take_bags_with_their_options(app, synthetic_ros1, tmp_path):
    help_text = run_tool(app, "track", "--help").stdout
    assert "ROS bag" in help_text and "--topics" in help_text and "--stamps" in help_text
    run_tool(app, "track", synthetic_ros1, "--calib", CALIB, "--topics", "/imu0,/cam0/image_raw,/cam1/image_raw",
             "--stamps", "bag", "--max-frames", "5", "--out", tmp_path / "track")
    assert os.path.isfile(tmp_path / "track" / "summary.json")
    run_tool(app, "bench", synthetic_ros1, "--calib", CALIB, "--frontends", "cpu", "--max-frames", "10",
             "--out", tmp_path / "bench")
    assert os.path.isfile(tmp_path / "bench" / "bench.json")
