#!/usr/bin/env python3
"""Writes the MCAP corpus seeds (fuzz/corpus/mcap/): tiny ROS 2 recordings (an Imu and a 3x2 mono8
Image message) laid out the ways the reader must handle: messages in a plain chunk with message
indexes and a summary, messages outside chunks with no summary, a zstd chunk (a frame of raw
blocks, so no zstd module is needed here) and a file cut inside its chunk. Written from the MCAP
specification, independently of src/vkvio/io/mcap_writer.cpp."""
import os
import struct
import sys
import zlib

MAGIC = b"\x89MCAP0\r\n"


def record(op, content):
    return struct.pack("<BQ", op, len(content)) + content


def string(s):
    raw = s.encode()
    return struct.pack("<I", len(raw)) + raw


def cdr_header(t_ns, frame_id):
    body = struct.pack("<iI", t_ns // 1_000_000_000, t_ns % 1_000_000_000)
    raw = frame_id.encode() + b"\0"
    return body + struct.pack("<I", len(raw)) + raw


def align(body, n):
    return body + b"\0" * ((n - len(body) % n) % n)


def cdr_imu(t_ns):
    body = cdr_header(t_ns, "imu0")
    body = align(body, 8)
    values = [0.0] * 13 + [0.1, 0.2, 0.3] + [0.0] * 9 + [0.0, 0.0, 9.81] + [0.0] * 9
    return b"\x00\x01\x00\x00" + body + struct.pack("<%dd" % len(values), *values)


def cdr_image(t_ns):
    body = cdr_header(t_ns, "cam0")
    body = align(body, 4) + struct.pack("<II", 2, 3)
    raw = b"mono8\0"
    body += struct.pack("<I", len(raw)) + raw
    body += b"\0"  # is_bigendian
    body = align(body, 4) + struct.pack("<I", 3) + struct.pack("<I", 6) + bytes(range(10, 16))
    return b"\x00\x01\x00\x00" + body


def schemas_and_channels():
    out = record(3, struct.pack("<H", 1) + string("sensor_msgs/msg/Imu") + string("ros2msg") + string("...")) 
    out += record(3, struct.pack("<H", 2) + string("sensor_msgs/msg/Image") + string("ros2msg") + string("..."))
    out += record(4, struct.pack("<HH", 0, 1) + string("/imu0") + string("cdr") + struct.pack("<I", 0))
    out += record(4, struct.pack("<HH", 1, 2) + string("/cam0/image_raw") + string("cdr") + struct.pack("<I", 0))
    return out


def messages():
    out = []
    for i in range(3):
        t = 1_000_000_000 + i * 50_000_000
        out.append((0, t, cdr_imu(t)))
        out.append((1, t, cdr_image(t)))
    return out


def message_record(channel, seq, t, data):
    return record(5, struct.pack("<HIQQ", channel, seq, t, t) + data)


def zstd_raw_frame(data):
    """A zstd frame of raw (stored) blocks: magic, a header with a 4-byte content size, blocks."""
    out = struct.pack("<I", 0xFD2FB528) + bytes([0b10100000]) + struct.pack("<I", len(data))
    pos = 0
    while True:
        block = data[pos:pos + 100_000]
        pos += len(block)
        last = 1 if pos >= len(data) else 0
        out += (last | (0 << 1) | (len(block) << 3)).to_bytes(3, "little") + block
        if last:
            return out


def chunked(compression="", cut=None):
    head = MAGIC + record(1, string("ros2") + string("make_mcap_seeds"))
    head += schemas_and_channels()
    plain = b""
    index = {}
    for seq, (channel, t, data) in enumerate(messages()):
        index.setdefault(channel, []).append((t, len(plain)))
        plain += message_record(channel, seq, t, data)
    stored = zstd_raw_frame(plain) if compression == "zstd" else plain
    chunk = struct.pack("<QQQI", 1_000_000_000, 1_100_000_000, len(plain), zlib.crc32(plain)) + string(compression)
    chunk += struct.pack("<Q", len(stored)) + stored
    out = head + record(6, chunk)
    for channel, entries in sorted(index.items()):
        array = b"".join(struct.pack("<QQ", t, off) for t, off in entries)
        out += record(7, struct.pack("<HI", channel, len(array)) + array)
    out += record(15, struct.pack("<I", zlib.crc32(out)))
    summary_start = len(out)
    out += schemas_and_channels()
    footer = struct.pack("<QQ", summary_start, 0)
    out += record(2, footer + struct.pack("<I", 0)) + MAGIC
    return out if cut is None else out[:cut]


def unchunked():
    out = MAGIC + record(1, string("ros2") + string("make_mcap_seeds")) + schemas_and_channels()
    for seq, (channel, t, data) in enumerate(messages()):
        out += message_record(channel, seq, t, data)
    out += record(15, struct.pack("<I", 0))
    return out + record(2, struct.pack("<QQI", 0, 0, 0)) + MAGIC


def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    seeds = {
        "plain_chunk.mcap": chunked(),
        "zstd_chunk.mcap": chunked("zstd"),
        "unchunked.mcap": unchunked(),
        "cut_in_chunk.mcap": chunked(cut=len(chunked()) * 2 // 3),
    }
    for name, data in seeds.items():
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "mcap"))
