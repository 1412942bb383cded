#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Reads a dataset folder (or bag), runs VkVIO on it and plots the trajectory and the per-frame
latency: the example of docs/python.md (typed: `mypy --strict` accepts it).

    python3 examples/python/plot_folder.py DATASET CALIB --out plot.png [--max-frames N]
"""
import argparse
from typing import Optional, Sequence

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vkvio  # noqa: E402


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", help="EuRoC/ASL folder, ROS 1 .bag or ROS 2 bag folder")
    parser.add_argument("calib", help="calibration (Basalt JSON, EuRoC folder, Kalibr YAML)")
    parser.add_argument("--frontend", default="cpu", choices=["cpu", "vulkan"])
    parser.add_argument("--max-frames", type=int)
    parser.add_argument("--out", default="plot.png")
    args = parser.parse_args(argv)

    calib = vkvio.Calibration.load(args.calib)
    dataset = vkvio.open_dataset(args.dataset, image_dtype="uint8")  # 8-bit images stay 8-bit
    print(dataset)
    odometry = vkvio.Odometry(calib, frontend=args.frontend, sync=True)

    def progress(done: int, total: int) -> None:
        if done % 100 == 0 or done == total:
            print(f"  {done}/{total} frames")

    results = vkvio.run(dataset, odometry, max_frames=args.max_frames, progress=progress)
    table = vkvio.results_array(results)  # one record per frame (NumPy structured array)
    with_pose = table[table["has_pose"]]
    print(f"{len(table)} frames, {len(with_pose)} poses, mean latency {np.nanmean(table['end_to_end_ms']):.2f} ms")
    if len(with_pose) == 0:
        print("no pose: the estimator did not initialise")
        return 1

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 8))
    gt = dataset.ground_truth
    if len(gt) >= 2:
        metrics = vkvio.evaluate(vkvio.trajectory_array(results), gt)
        top.plot(gt[:, 1], gt[:, 2], "k--", label="ground truth")
        top.set_title(f"ATE {metrics['ate_rmse_m']:.3f} m (estimate not aligned in the plot)")
    top.plot(with_pose["position"][:, 0], with_pose["position"][:, 1], "b-", label=f"VkVIO ({odometry.frontend_name})")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.axis("equal")
    top.legend()
    bottom.plot(table["frame_index"], table["end_to_end_ms"], "r.", markersize=2)
    bottom.set_xlabel("frame")
    bottom.set_ylabel("end-to-end [ms]")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
