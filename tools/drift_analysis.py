#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Long-span drift of estimated trajectories against ground truth (docs/accuracy.md).

    drift_analysis.py --gt GT.csv [--calib CALIB.json] [--align-s 2] [--skip-s 0] [--out DIR] LABEL=EST ...

GT: EuRoC ground truth (`vkvio simulate` writes 17 columns with the true biases). EST: a vkvio
trajectory.csv (EuRoC), a TUM file (Basalt's trajectory.txt) or a backend_replay --states CSV (with
velocity and biases). Each estimate is aligned to the ground truth on its first --align-s seconds
by yaw and translation only (the directions VIO cannot observe), so that what grows afterwards is
drift: yaw error, tilt error (roll/pitch: gravity direction) and position error over time. Also the
SE(3)-aligned position error over the whole run (what ATE takes the RMS of). With --calib, the
estimated biases are compared with the simulator's true ones minus the calibration's static biases
(the estimator's biases are on top of those). --skip-s leaves out the first seconds (a window that
starts in motion: both systems start from zero velocity, and their first poses are off). Prints one line per estimate; with --out writes
drift.png, biases.png (if any estimate has biases) and drift.json.
"""
import argparse
import json
import math
import os
import sys

import numpy as np


def quat_to_rot(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def rot_log(R):
    c = max(-1.0, min(1.0, (np.trace(R) - 1) / 2))
    a = math.acos(c)
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return v * (0.5 if a < 1e-9 else a / (2 * math.sin(a)))


def read_trajectory(path):
    """Returns t_ns (N), p (N×3), R (N×3×3), extra (N×k or None: v, bg, ba for states/GT files)."""
    rows = []
    tum = False
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if "," not in line:
                tum = True
            rows.append([float(v) for v in line.replace(",", " ").split()])
    if not rows:
        sys.exit(f"drift_analysis.py: {path}: no poses")
    a = np.array(rows)
    if tum:  # t_s tx ty tz qx qy qz qw
        t = np.round(a[:, 0] * 1e9).astype(np.int64)
        p = a[:, 1:4]
        R = np.array([quat_to_rot(r[7], r[4], r[5], r[6]) for r in a])
        return t, p, R, None
    t = a[:, 0].astype(np.int64)
    p = a[:, 1:4]
    R = np.array([quat_to_rot(*r[4:8]) for r in a])
    extra = a[:, 8:17] if a.shape[1] >= 17 else None
    return t, p, R, extra


def associate(t_est, t_gt, max_dt_ns=5_000_000):
    idx = np.searchsorted(t_gt, t_est)
    idx = np.clip(idx, 1, len(t_gt) - 1)
    left = t_gt[idx - 1]
    right = t_gt[idx]
    idx = np.where(np.abs(t_est - left) <= np.abs(right - t_est), idx - 1, idx)
    ok = np.abs(t_gt[idx] - t_est) <= max_dt_ns
    return idx, ok


def yaw_of(R):
    return math.atan2(R[1, 0], R[0, 0])


def align_yaw_translation(p_est, R_est, p_gt, R_gt):
    """Yaw θ and translation t minimising Σ|Rz(θ) p_est + t − p_gt|² (positions), θ from positions when
    they span enough, else from the mean heading difference."""
    mu_e, mu_g = p_est.mean(0), p_gt.mean(0)
    de, dg = p_est - mu_e, p_gt - mu_g
    spread = np.linalg.norm(de[:, :2], axis=1).max() if len(de) else 0.0
    if spread > 0.2:
        s = np.sum(de[:, 0] * dg[:, 1] - de[:, 1] * dg[:, 0])
        c = np.sum(de[:, 0] * dg[:, 0] + de[:, 1] * dg[:, 1])
        theta = math.atan2(s, c)
    else:
        d = [yaw_of(Rg @ Re.T) for Re, Rg in zip(R_est, R_gt)]
        theta = math.atan2(np.mean(np.sin(d)), np.mean(np.cos(d)))
    Rz = np.array([[math.cos(theta), -math.sin(theta), 0], [math.sin(theta), math.cos(theta), 0], [0, 0, 1]])
    return Rz, mu_g - Rz @ mu_e


def align_se3(p_est, p_gt):
    mu_e, mu_g = p_est.mean(0), p_gt.mean(0)
    H = (p_est - mu_e).T @ (p_gt - mu_g)
    U, _, Vt = np.linalg.svd(H)
    D = np.diag([1, 1, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, mu_g - R @ mu_e


def analyse(label, path, gt, align_s, calib_bias, skip_s=0.0):
    t, p, R, extra = read_trajectory(path)
    keep = (t - t[0]) * 1e-9 >= skip_s
    t, p, R = t[keep], p[keep], R[keep]
    extra = extra[keep] if extra is not None else None
    t_gt, p_gt_all, R_gt_all, extra_gt = gt
    idx, ok = associate(t, t_gt)
    t, p, R = t[ok], p[ok], R[ok]
    extra = extra[ok] if extra is not None else None
    p_gt, R_gt = p_gt_all[idx[ok]], R_gt_all[idx[ok]]
    ts = (t - t[0]) * 1e-9
    first = ts <= align_s
    Rz, tz = align_yaw_translation(p[first], R[first], p_gt[first], R_gt[first])
    pa = p @ Rz.T + tz
    err_rot = np.array([rot_log((Rz @ Re) @ Rg.T) for Re, Rg in zip(R, R_gt)])  # world-frame error
    yaw_err = np.degrees(err_rot[:, 2])
    tilt_err = np.degrees(np.linalg.norm(err_rot[:, :2], axis=1))
    pos_err = np.linalg.norm(pa - p_gt, axis=1)
    Rs, tse = align_se3(p, p_gt)
    ate_err = np.linalg.norm(p @ Rs.T + tse - p_gt, axis=1)
    res = {"label": label, "path": path, "poses": int(len(t)), "duration_s": float(ts[-1]),
           "ate_se3_m": float(np.sqrt(np.mean(ate_err ** 2))),
           "yaw_err_end_deg": float(yaw_err[-1]), "yaw_err_max_abs_deg": float(np.abs(yaw_err).max()),
           "yaw_err_rms_deg": float(np.sqrt(np.mean(yaw_err ** 2))),
           "tilt_err_rms_deg": float(np.sqrt(np.mean(tilt_err ** 2))),
           "pos_drift_end_m": float(pos_err[-1]), "pos_drift_max_m": float(pos_err.max()),
           "series": {"t_s": ts.tolist(), "yaw_err_deg": yaw_err.tolist(), "tilt_err_deg": tilt_err.tolist(),
                      "pos_drift_m": pos_err.tolist(), "ate_err_m": ate_err.tolist()}}
    # Horizontal drift explained by yaw alone: the GT path rotated by the yaw error about the start.
    if extra is not None and extra_gt is not None:
        eg = extra_gt[idx[ok]]
        bg_true = eg[:, 3:6] - (calib_bias[0] if calib_bias else 0)
        ba_true = eg[:, 6:9] - (calib_bias[1] if calib_bias else 0)
        bg_err = extra[:, 3:6] - bg_true
        ba_err = extra[:, 6:9] - ba_true
        v_err = np.linalg.norm(extra[:, 0:3] @ Rz.T - eg[:, 0:3], axis=1)
        res["gyro_bias_err_rms_rad_s"] = np.sqrt(np.mean(bg_err ** 2, axis=0)).tolist()
        res["accel_bias_err_rms_m_s2"] = np.sqrt(np.mean(ba_err ** 2, axis=0)).tolist()
        res["vel_err_rms_m_s"] = float(np.sqrt(np.mean(v_err ** 2)))
        res["series"].update({"bg_est": extra[:, 3:6].tolist(), "bg_true": bg_true.tolist(),
                              "ba_est": extra[:, 6:9].tolist(), "ba_true": ba_true.tolist()})
    return res


def calib_biases(path):
    with open(path) as f:
        j = json.load(f)
    v = j.get("value0", j)
    bg = np.array(v.get("calib_gyro_bias", [0, 0, 0])[:3], dtype=float)
    ba = np.array(v.get("calib_accel_bias", [0, 0, 0])[:3], dtype=float)
    return bg, ba


def plot(results, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for r in results:
        s = r["series"]
        ax[0].plot(s["t_s"], s["yaw_err_deg"], label=r["label"])
        ax[1].plot(s["t_s"], s["tilt_err_deg"], label=r["label"])
        ax[2].plot(s["t_s"], s["pos_drift_m"], label=r["label"])
    ax[0].set_ylabel("yaw error [deg]")
    ax[1].set_ylabel("tilt error [deg]")
    ax[2].set_ylabel("position drift [m]")
    ax[2].set_xlabel("time [s] (aligned on the first seconds: yaw + translation)")
    for a in ax:
        a.grid(True, alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "drift.png"), dpi=90)
    with_bias = [r for r in results if "bg_est" in r["series"]]
    if with_bias:
        fig, ax = plt.subplots(2, 3, figsize=(11, 5.5), sharex=True)
        names = "xyz"
        for r in with_bias:
            s = r["series"]
            for k in range(3):
                ax[0, k].plot(s["t_s"], [b[k] for b in s["bg_est"]], label=r["label"])
                ax[1, k].plot(s["t_s"], [b[k] for b in s["ba_est"]], label=r["label"])
        s = with_bias[0]["series"]
        for k in range(3):
            ax[0, k].plot(s["t_s"], [b[k] for b in s["bg_true"]], "k--", label="true")
            ax[1, k].plot(s["t_s"], [b[k] for b in s["ba_true"]], "k--", label="true")
            ax[0, k].set_title(f"gyro bias {names[k]} [rad/s]", fontsize=9)
            ax[1, k].set_title(f"accel bias {names[k]} [m/s²]", fontsize=9)
            ax[1, k].set_xlabel("time [s]")
        ax[0, 0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "biases.png"), dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gt", required=True)
    ap.add_argument("--calib")
    ap.add_argument("--align-s", type=float, default=2.0)
    ap.add_argument("--skip-s", type=float, default=0.0)
    ap.add_argument("--out")
    ap.add_argument("estimates", nargs="+", help="LABEL=PATH")
    a = ap.parse_args()
    gt = read_trajectory(a.gt)
    cb = calib_biases(a.calib) if a.calib else None
    results = []
    for e in a.estimates:
        label, _, path = e.partition("=")
        if not path:
            label, path = os.path.basename(e), e
        r = analyse(label, path, gt, a.align_s, cb, a.skip_s)
        results.append(r)
        line = (f"{label:24s} ATE {r['ate_se3_m']:.4f} m  yaw err end {r['yaw_err_end_deg']:+.3f} deg max "
                f"{r['yaw_err_max_abs_deg']:.3f}  tilt rms {r['tilt_err_rms_deg']:.3f} deg  pos drift end "
                f"{r['pos_drift_end_m']:.3f} m max {r['pos_drift_max_m']:.3f}")
        if "gyro_bias_err_rms_rad_s" in r:
            line += ("  bg err rms " + " ".join(f"{v:.2e}" for v in r["gyro_bias_err_rms_rad_s"]) + "  ba err rms "
                     + " ".join(f"{v:.2e}" for v in r["accel_bias_err_rms_m_s2"]) + f"  v err {r['vel_err_rms_m_s']:.3f}")
        print(line)
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        plot(results, a.out)
        with open(os.path.join(a.out, "drift.json"), "w") as f:
            json.dump([{k: v for k, v in r.items() if k != "series"} for r in results], f, indent=2)


if __name__ == "__main__":
    main()
