#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Makes ROS bags of an EuRoC/ASL folder: a ROS 1 .bag with Debian's python3-rosbag, and a ROS 2
bag (metadata.yaml + SQLite .db3 with CDR-serialized messages) written here from the published
layout, so neither needs a ROS installation. Topics: /camK/image_raw (sensor_msgs/Image mono8 or
mono16, or CompressedImage holding the folder's PNG file) and /imu0 (sensor_msgs/Imu). Each
message's bag time is its stamp plus --receive-delay-ns."""
import argparse
import csv
import io
import os
import sqlite3
import struct

import numpy as np
from PIL import Image


def read_asl(root):
    mav0 = os.path.join(root, "mav0")
    cams = []
    k = 0
    while os.path.isdir(os.path.join(mav0, f"cam{k}")):
        rows = []
        with open(os.path.join(mav0, f"cam{k}", "data.csv")) as f:
            for row in csv.reader(f):
                if row and not row[0].startswith("#"):
                    rows.append((int(row[0]), os.path.join(mav0, f"cam{k}", "data", row[1].strip())))
        cams.append(rows)
        k += 1
    imu = []
    with open(os.path.join(mav0, "imu0", "data.csv")) as f:
        for row in csv.reader(f):
            if row and not row[0].startswith("#"):
                imu.append((int(row[0]), [float(v) for v in row[1:4]], [float(v) for v in row[4:7]]))
    return cams, imu


def load_pixels(path):
    """(encoding, step, bytes) of a PNG as sensor_msgs/Image would carry it."""
    image = Image.open(path)
    array = np.array(image)
    if array.dtype == np.uint8 and array.ndim == 2:
        return "mono8", array.shape[1], array.tobytes(), array.shape
    if array.dtype in (np.uint16, np.int32) and array.ndim == 2:
        array = array.astype("<u2")
        return "mono16", array.shape[1] * 2, array.tobytes(), array.shape
    raise SystemExit(f"{path}: unsupported PNG mode {image.mode}")


def compressed_bytes(png, kind):
    """The folder's PNG file as is, or that image as a greyscale JPEG (quality 95)."""
    if kind == "png":
        with open(png, "rb") as f:
            return f.read()
    out = io.BytesIO()
    Image.open(png).convert("L").save(out, format="JPEG", quality=95)
    return out.getvalue()


def events(cams, imu, args):
    """(receive time, kind, topic, payload) in receive order; IMU before images at equal times."""
    delay_ns = args.receive_delay_ns
    out = []
    if not args.no_imu:
        for t, gyro, accel in imu:
            out.append((t + delay_ns, 0, "/imu0", (t, gyro, accel)))
    for k, rows in enumerate(cams):
        for i, (t, path) in enumerate(rows):
            if k == 1 and args.drop_cam1_every and i % args.drop_cam1_every == args.drop_cam1_every - 1:
                continue
            stamp = t + (args.cam1_offset_ns if k == 1 else 0)
            out.append((stamp + delay_ns, 1 + k, f"/cam{k}/image_raw", (stamp, path)))
    out.sort(key=lambda e: (e[0], e[1]))
    return out


# ---- ROS 1 -------------------------------------------------------------------------------------
def write_ros1(path, cams, imu, args):
    import rosbag
    import rospy
    from sensor_msgs.msg import CompressedImage
    from sensor_msgs.msg import Image as ImageMsg
    from sensor_msgs.msg import Imu

    def stamp(t):
        return rospy.Time(t // 1_000_000_000, t % 1_000_000_000)

    with rosbag.Bag(path, "w", compression=args.compression) as bag:
        for receive_t, kind, topic, payload in events(cams, imu, args):
            if kind == 0:
                t, gyro, accel = payload
                msg = Imu()
                msg.header.stamp = stamp(t)
                msg.header.frame_id = "imu0"
                msg.orientation.w = 1.0
                msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = gyro
                msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = accel
            else:
                t, png = payload
                if args.images in ("png", "jpeg"):
                    msg = CompressedImage()
                    msg.format = args.images
                    msg.data = compressed_bytes(png, args.images)
                else:
                    msg = ImageMsg()
                    enc, step, data, shape = load_pixels(png)
                    msg.height, msg.width = shape
                    msg.encoding, msg.step, msg.data = args.encoding or enc, step, data
                msg.header.stamp = stamp(t)
                msg.header.frame_id = topic.split("/")[1]
            bag.write(topic, msg, stamp(receive_t))


# ---- ROS 2 (CDR) -------------------------------------------------------------------------------
class Cdr:
    """Little-endian CDR: primitives aligned to their size from the end of the 4-byte header."""

    def __init__(self):
        self.body = bytearray()

    def _align(self, n):
        self.body += b"\0" * ((n - len(self.body) % n) % n)

    def put(self, fmt, value):
        self._align(struct.calcsize(fmt))
        self.body += struct.pack("<" + fmt, value)

    def string(self, s):
        raw = s.encode() + b"\0"
        self.put("I", len(raw))
        self.body += raw

    def octets(self, data):
        self.put("I", len(data))
        self.body += data

    def header(self, t, frame_id):
        self.put("i", t // 1_000_000_000)
        self.put("I", t % 1_000_000_000)
        self.string(frame_id)

    def bytes(self):
        return b"\x00\x01\x00\x00" + bytes(self.body)


def cdr_imu(t, gyro, accel):
    c = Cdr()
    c.header(t, "imu0")
    for v in (0.0, 0.0, 0.0, 1.0):
        c.put("d", v)
    for block in (None, gyro, None, accel, None):
        for v in ([0.0] * 9 if block is None else block):
            c.put("d", v)
    return c.bytes()


def cdr_image(t, frame_id, png, kind, encoding=None):
    c = Cdr()
    c.header(t, frame_id)
    if kind in ("png", "jpeg"):
        c.string(kind)
        c.octets(compressed_bytes(png, kind))
    else:
        enc, step, data, shape = load_pixels(png)
        c.put("I", shape[0])
        c.put("I", shape[1])
        c.string(encoding or enc)
        c.put("B", 0)
        c.put("I", step)
        c.octets(data)
    return c.bytes()


def write_ros2(folder, cams, imu, args):
    os.makedirs(folder, exist_ok=True)
    name = os.path.basename(os.path.normpath(folder)) + "_0.db3"
    db_path = os.path.join(folder, name)
    if os.path.exists(db_path):
        os.remove(db_path)
    db = sqlite3.connect(db_path)
    db.executescript("""
        CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
        CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                            serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
        CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,
                              data BLOB NOT NULL);
        CREATE INDEX timestamp_idx ON messages (timestamp ASC);
        INSERT INTO schema VALUES (3, 'humble');
    """)
    image_type = "sensor_msgs/msg/CompressedImage" if args.images != "raw" else "sensor_msgs/msg/Image"
    topics = {} if args.no_imu else {"/imu0": (1, "sensor_msgs/msg/Imu")}
    for k in range(len(cams)):
        topics[f"/cam{k}/image_raw"] = (2 + k, image_type)
    for topic, (tid, ttype) in topics.items():
        db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')", (tid, topic, ttype))
    counts = {topic: 0 for topic in topics}
    first = last = None
    for receive_t, kind, topic, payload in events(cams, imu, args):
        data = cdr_imu(*payload) if kind == 0 else cdr_image(payload[0], topic.split("/")[1], payload[1], args.images,
                                                                        args.encoding)
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)",
                   (topics[topic][0], receive_t, data))
        counts[topic] += 1
        first = receive_t if first is None else first
        last = receive_t
    db.commit()
    db.close()
    lines = ["rosbag2_bagfile_information:", "  version: 5", "  storage_identifier: sqlite3",
             "  relative_file_paths:", f"    - {name}", "  duration:", f"    nanoseconds: {last - first}",
             "  starting_time:", f"    nanoseconds_since_epoch: {first}", f"  message_count: {sum(counts.values())}",
             "  topics_with_message_count:"]
    for topic, (tid, ttype) in topics.items():
        lines += ["    - topic_metadata:", f"        name: {topic}", f"        type: {ttype}",
                  "        serialization_format: cdr", "        offered_qos_profiles: ''",
                  f"      message_count: {counts[topic]}"]
    lines += ["  compression_format: ''", "  compression_mode: ''", ""]
    with open(os.path.join(folder, "metadata.yaml"), "w") as f:
        f.write("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("asl", help="EuRoC/ASL folder (holding mav0/)")
    parser.add_argument("--ros1", help="ROS 1 .bag to write")
    parser.add_argument("--ros2", help="ROS 2 bag folder to write")
    parser.add_argument("--compression", default="none", choices=["none", "bz2", "lz4"], help="ROS 1 chunks")
    parser.add_argument("--images", default="raw", choices=["raw", "png", "jpeg"],
                        help="Image, or CompressedImage holding the PNG file or a JPEG of it")
    parser.add_argument("--receive-delay-ns", type=int, default=1_000_000)
    # Faults for the bad-bag tests.
    parser.add_argument("--no-imu", action="store_true", help="leave the IMU topic out")
    parser.add_argument("--encoding", help="label raw images with this encoding instead of theirs")
    parser.add_argument("--cam1-offset-ns", type=int, default=0, help="shift cam1's stamps")
    parser.add_argument("--drop-cam1-every", type=int, default=0, help="leave out every K-th image of cam1")
    args = parser.parse_args()
    cams, imu = read_asl(args.asl)
    if args.ros1:
        write_ros1(args.ros1, cams, imu, args)
    if args.ros2:
        write_ros2(args.ros2, cams, imu, args)


if __name__ == "__main__":
    main()
