#!/usr/bin/env python3
"""Writes the PNG corpus seeds (fuzz/corpus/png/): tiny images of every colour type and bit depth
that io/png_io.cpp handles, so the fuzzer starts inside each of its decoding paths."""
import os
import struct
import sys
import zlib


def chunk(kind, payload):
    body = kind + payload
    return struct.pack(">I", len(payload)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def png(width, height, bit_depth, colour_type, rows, extra_chunks=()):
    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    raw = b"".join(b"\x00" + row for row in rows)  # filter type 0 on every row
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
    for kind, payload in extra_chunks:
        out += chunk(kind, payload)
    return out + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    w, h = 5, 3
    seeds = {
        "grey8.png": png(w, h, 8, 0, [bytes((x * 40 + y) % 256 for x in range(w)) for y in range(h)]),
        "grey16.png": png(w, h, 16, 0, [b"".join(struct.pack(">H", x * 9000 + y) for x in range(w)) for y in range(h)]),
        "grey1.png": png(w, h, 1, 0, [bytes([0b10100000 >> y]) for y in range(h)]),
        "rgb8.png": png(w, h, 8, 2, [bytes(v for x in range(w) for v in (x * 50, y * 80, 7)) for y in range(h)]),
        "rgba16.png": png(w, h, 16, 6, [b"".join(struct.pack(">HHHH", x, y, 3, 65535) for x in range(w)) for y in range(h)]),
        "grey_alpha8.png": png(w, h, 8, 4, [bytes(v for x in range(w) for v in (x * 30, 255)) for y in range(h)]),
        "palette2.png": png(w, h, 2, 3, [bytes([0b00011011]) + bytes([0b11000000]) for _ in range(h)],
                            [(b"PLTE", bytes([0, 0, 0, 90, 90, 90, 180, 180, 180, 255, 255, 255]))]),
    }
    seeds["truncated.png"] = seeds["grey8.png"][:40]
    for name, data in seeds.items():
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "png"))
