#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes data/euroc_v101_frames/ (the real EuRoC V1_01 stereo frames the tests need, shipped so
that the test suite runs without ../shared) from ../shared/data/euroc_v101_first95.

Frames FIRST .. FIRST+COUNT-1 of both cameras, their data.csv rows and sensor.yaml files, and the
IMU and ground-truth rows from the first frame's time to 0.5 s after the last (a frame needs IMU
after it to be preintegrated up to). Frames from index 21 on: V1_01's ground truth starts there.

The source PNGs are stored with deflate level 0 (362 KB each); this re-encodes them losslessly
(each row's PNG filter chosen by the smallest sum of absolute residuals, zlib level 9), then
decodes the result and checks every pixel against the source's. Python's standard library only.

usage: scripts/make_euroc_excerpt.py [--shared DIR] [--first 21] [--count 12] [--out data/euroc_v101_frames]
"""
import argparse
import os
import shutil
import struct
import sys
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def read_png_grey8(path):
    """(width, height, rows) of an 8-bit greyscale, non-interlaced PNG; raises on anything else."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != PNG_SIGNATURE:
        raise ValueError(f"{path}: not a PNG")
    pos, ihdr, idat = 8, None, bytearray()
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            ihdr = body
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", ihdr)
    if depth != 8 or colour != 0 or interlace != 0:
        raise ValueError(f"{path}: expected 8-bit grey non-interlaced, got depth {depth} colour {colour}")
    raw = zlib.decompress(bytes(idat))
    rows, prev = [], bytearray(width)
    for y in range(height):
        line = raw[y * (width + 1):(y + 1) * (width + 1)]
        kind, row = line[0], bytearray(line[1:])
        for x in range(width):
            a = row[x - 1] if x else 0
            b = prev[x]
            c = prev[x - 1] if x else 0
            row[x] = (row[x] + predict(kind, a, b, c)) & 0xFF
        rows.append(bytes(row))
        prev = row
    return width, height, rows


def predict(kind, a, b, c):
    if kind == 0:
        return 0
    if kind == 1:
        return a
    if kind == 2:
        return b
    if kind == 3:
        return (a + b) // 2
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    return a if pa <= pb and pa <= pc else (b if pb <= pc else c)


def filtered_rows(rows, width):
    """Each row with the filter whose residuals have the smallest sum of |signed byte| (libpng's heuristic)."""
    out, prev = bytearray(), bytes(width)
    for row in rows:
        best = None
        for kind in range(5):
            line = bytearray([kind])
            for x in range(width):
                a = row[x - 1] if x else 0
                c = prev[x - 1] if x else 0
                line.append((row[x] - predict(kind, a, prev[x], c)) & 0xFF)
            cost = sum(v if v < 128 else 256 - v for v in line[1:])
            if best is None or cost < best[0]:
                best = (cost, line)
        out += best[1]
        prev = row
    return bytes(out)


def chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)


def write_png_grey8(path, width, height, rows):
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    idat = zlib.compress(filtered_rows(rows, width), 9)
    with open(path, "wb") as f:
        f.write(PNG_SIGNATURE + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b""))


def csv_rows(path):
    with open(path) as f:
        lines = f.read().splitlines()
    return [l for l in lines if l.startswith("#")], [l for l in lines if l and not l.startswith("#")]


def main():
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--shared", default=os.environ.get("VKVIO_SHARED_DIR", os.path.join(repo, "..", "shared")))
    parser.add_argument("--first", type=int, default=21)
    parser.add_argument("--count", type=int, default=12)
    parser.add_argument("--out", default=os.path.join(repo, "data", "euroc_v101_frames"))
    args = parser.parse_args()
    src = os.path.join(args.shared, "data", "euroc_v101_first95", "mav0")
    dst = os.path.join(args.out, "mav0")
    if os.path.exists(args.out):
        sys.exit(f"error: {args.out} already exists (remove it first)")

    frame_t_ns = []
    for cam in ("cam0", "cam1"):
        header, rows = csv_rows(os.path.join(src, cam, "data.csv"))
        chosen = rows[args.first:args.first + args.count]
        if len(chosen) != args.count:
            sys.exit(f"error: {cam}/data.csv has {len(rows)} frames, fewer than {args.first + args.count}")
        os.makedirs(os.path.join(dst, cam, "data"))
        shutil.copyfile(os.path.join(src, cam, "sensor.yaml"), os.path.join(dst, cam, "sensor.yaml"))
        with open(os.path.join(dst, cam, "data.csv"), "w") as f:
            f.write("\n".join(header + chosen) + "\n")
        times = [int(r.split(",")[0]) for r in chosen]
        if frame_t_ns and times != frame_t_ns:
            sys.exit("error: cam0 and cam1 have different timestamps")
        frame_t_ns = times
        for row in chosen:
            name = row.split(",")[1].strip()
            source = os.path.join(src, cam, "data", name)
            target = os.path.join(dst, cam, "data", name)
            width, height, pixels = read_png_grey8(source)
            write_png_grey8(target, width, height, pixels)
            if read_png_grey8(target) != (width, height, pixels):
                sys.exit(f"error: {target}: pixels differ from {source}")
            print(f"{cam}/{name}: {os.path.getsize(source)} -> {os.path.getsize(target)} bytes, pixels identical")

    end_t_ns = frame_t_ns[-1] + 500_000_000
    for folder in ("imu0", "state_groundtruth_estimate0"):
        header, rows = csv_rows(os.path.join(src, folder, "data.csv"))
        kept = [r for r in rows if frame_t_ns[0] <= int(r.split(",")[0]) <= end_t_ns]
        os.makedirs(os.path.join(dst, folder))
        shutil.copyfile(os.path.join(src, folder, "sensor.yaml"), os.path.join(dst, folder, "sensor.yaml"))
        with open(os.path.join(dst, folder, "data.csv"), "w") as f:
            f.write("\n".join(header + kept) + "\n")
        print(f"{folder}/data.csv: {len(kept)} of {len(rows)} rows")
    shutil.copyfile(os.path.join(src, "body.yaml"), os.path.join(dst, "body.yaml"))
    shutil.copyfile(os.path.join(src, "..", "LICENSE.md"), os.path.join(args.out, "LICENSE.md"))


if __name__ == "__main__":
    main()
