#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs VkVIO on a dataset folder or ROS bag from Python and plots the trajectory.

    PYTHONPATH=build/python python3 examples/python/run_sequence.py DATASET --calib CALIB.json --out traj.png
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402

import vkvio  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", help="EuRoC/ASL folder, ROS 1 .bag or ROS 2 bag folder")
    parser.add_argument("--calib", required=True, help="calibration (Basalt JSON, EuRoC folder, Kalibr YAML)")
    parser.add_argument("--config", help="Basalt config JSON")
    parser.add_argument("--frontend", default="cpu", choices=["cpu", "vulkan"])
    parser.add_argument("--sync", action="store_true", help="deterministic: everything on this thread")
    parser.add_argument("--max-frames", type=int)
    parser.add_argument("--out", default="trajectory.png", help="plot to write")
    args = parser.parse_args()

    calib = vkvio.Calibration.load(args.calib)
    dataset = vkvio.open_dataset(args.dataset)
    odometry = vkvio.Odometry(calib, config=args.config, frontend=args.frontend, sync=args.sync)
    results = vkvio.run(dataset, odometry, max_frames=args.max_frames)
    est = vkvio.trajectory_array(results)
    print(f"{args.dataset}: {len(results)} frames, {len(est)} poses ({odometry.frontend_name} frontend)")
    if len(est) == 0:
        sys.exit("no pose: the estimator did not initialise")

    gt = dataset.ground_truth
    fig, ax = plt.subplots(figsize=(6, 6))
    if len(gt) >= 2:
        metrics = vkvio.evaluate(est, gt)
        print(f"ATE {metrics['ate_rmse_m']:.4f} m, RTE {metrics['rte_rmse_m']:.4f} m over {metrics['n']} poses")
        ax.plot(gt[:, 1], gt[:, 2], "k--", label="ground truth")
        ax.set_title(f"ATE {metrics['ate_rmse_m']:.3f} m (estimate not aligned in the plot)")
    ax.plot(est[:, 1], est[:, 2], "b-", label=f"VkVIO ({odometry.frontend_name})")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.axis("equal")
    ax.legend()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
