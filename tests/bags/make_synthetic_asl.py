#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes a small synthetic EuRoC/ASL stereo sequence for synthetic_calib.json beside this file
(two pinhole cameras, f = 400 px, cam1 0.1 m to the right of cam0, IMU frame = cam0 frame): a
textured plane 3.33 m in front (12 px disparity) seen by a camera moving at constant velocity
(the crops slide 2 px right and 1 px down per frame), and a 200 Hz IMU measuring only gravity
(camera y axis down). Enough for the VIO to track, triangulate and output poses; the bag tests
compare the trajectory from this folder with the one from bags made of it."""
import argparse
import os

import numpy as np
from PIL import Image

WIDTH, HEIGHT = 752, 480
FIRST_NS = 1_403_715_273_262_142_976
FRAME_NS = 50_000_000
IMU_NS = 5_000_000


def texture(rng, width, height):
    noise = rng.random((height, width))
    # Smooth in the frequency domain: corners a FAST detector finds, gradients KLT can follow.
    fy = np.fft.fftfreq(height)[:, None]
    fx = np.fft.fftfreq(width)[None, :]
    smooth = np.real(np.fft.ifft2(np.fft.fft2(noise) * np.exp(-(fx**2 + fy**2) * 300.0)))
    smooth = (smooth - smooth.min()) / (smooth.max() - smooth.min())
    return (smooth * 235 + 10).astype(np.uint8)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("out")
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    big = texture(rng, WIDTH + 4 * args.frames + 40, HEIGHT + 2 * args.frames + 20)
    mav0 = os.path.join(args.out, "mav0")
    for cam in range(2):
        os.makedirs(os.path.join(mav0, f"cam{cam}", "data"), exist_ok=True)
        with open(os.path.join(mav0, f"cam{cam}", "data.csv"), "w") as f:
            f.write("#timestamp [ns],filename\n")
            for i in range(args.frames):
                t = FIRST_NS + i * FRAME_NS
                x0 = 10 + 2 * i + (12 if cam == 1 else 0)
                y0 = 10 + i
                Image.fromarray(big[y0:y0 + HEIGHT, x0:x0 + WIDTH]).save(
                    os.path.join(mav0, f"cam{cam}", "data", f"{t}.png"))
                f.write(f"{t},{t}.png\n")
    os.makedirs(os.path.join(mav0, "imu0"), exist_ok=True)
    with open(os.path.join(mav0, "imu0", "data.csv"), "w") as f:
        f.write("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n")
        t = FIRST_NS - 200_000_000
        end = FIRST_NS + args.frames * FRAME_NS + 100_000_000
        while t < end:
            w = rng.normal(0.0, 0.002, 3)
            a = np.array([0.0, -9.81, 0.0]) + rng.normal(0.0, 0.02, 3)
            f.write(f"{t},{w[0]!r},{w[1]!r},{w[2]!r},{a[0]!r},{a[1]!r},{a[2]!r}\n")
            t += IMU_NS


if __name__ == "__main__":
    main()
