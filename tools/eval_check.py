#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Independent ATE/RTE computation (numpy only) to cross-check `vkvio eval`.

Written separately from the C++ code on purpose: same definitions (docs/file_formats.md),
different implementation (vectorised numpy, its own parser, its own slerp and Umeyama).

usage: eval_check.py EST GT [--align se3|sim3|none] [--rte-delta 6] [--max-gt-gap-ms 110]
prints one JSON object with ate_rmse_m, ate_mean_m, ate_median_m, ate_max_m, rte_rmse_m, n, n_rte, scale.
"""
import argparse
import json
import os
import sys

import numpy as np


def load(path):
    """Returns (t_ns int64[n], p float[n,3], q float[n,4] as w,x,y,z). TUM or EuRoC by content."""
    if os.path.isdir(path):
        for c in ("mav0/state_groundtruth_estimate0/data.csv", "mav0/gt/data.csv", "mav0/mocap0/data.csv",
                  "groundtruth.csv", "trajectory.csv"):
            if os.path.isfile(os.path.join(path, c)):
                path = os.path.join(path, c)
                break
    rows = []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            if not rows and not (s[0].isdigit() or s[0] in "+-."):
                continue  # header without '#'
            rows.append(s)
    if not rows:
        sys.exit(f"{path}: no poses")
    t, p, q = [], [], []
    if "," in rows[0]:  # EuRoC: t_ns, p xyz, q wxyz, extra columns ignored
        for s in rows:
            c = [x.strip() for x in s.split(",")]
            t.append(int(c[0]))
            p.append([float(x) for x in c[1:4]])
            q.append([float(x) for x in c[4:8]])
    else:  # TUM: t_s, p xyz, q xyzw
        for s in rows:
            c = s.split()
            if len(c) != 8:
                sys.exit(f"{path}: expected 8 values per line (TUM), found {len(c)}")
            whole, _, frac = c[0].partition(".")
            t.append(int(whole) * 10**9 + int((frac + "000000000")[:9] or 0))
            p.append([float(x) for x in c[1:4]])
            x, y, z, w = (float(v) for v in c[4:8])
            q.append([w, x, y, z])
    q = np.asarray(q, dtype=float)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return np.asarray(t, dtype=np.int64), np.asarray(p, dtype=float), q


def quat_to_matrix(q):
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def slerp(q0, q1, a):
    dot = np.sum(q0 * q1, axis=1)
    q1 = np.where(dot[:, None] < 0, -q1, q1)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    small = theta < 1e-9
    sin_theta = np.where(small, 1.0, np.sin(theta))
    w0 = np.where(small, 1 - a, np.sin((1 - a) * theta) / sin_theta)
    w1 = np.where(small, a, np.sin(a * theta) / sin_theta)
    q = w0[:, None] * q0 + w1[:, None] * q1
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def associate(t_est, t_gt, max_gap_ns):
    """Indices of associated estimates and (j, alpha) into GT with t_j <= t < t_{j+1}."""
    j = np.searchsorted(t_gt, t_est, side="right") - 1
    inside = (j >= 0) & (j < len(t_gt) - 1)
    jc = np.clip(j, 0, len(t_gt) - 2)
    gap_ok = (t_gt[jc + 1] - t_gt[jc]) <= max_gap_ns
    keep = np.nonzero(inside & gap_ok)[0]
    jk = j[keep]
    alpha = (t_est[keep] - t_gt[jk]).astype(float) / (t_gt[jk + 1] - t_gt[jk]).astype(float)
    return keep, jk, alpha


def umeyama(x, y, with_scale):
    """s, R, t minimising |y - (s R x + t)|^2 over rotations (no reflections)."""
    mx, my = x.mean(0), y.mean(0)
    xc, yc = x - mx, y - my
    cov = yc.T @ xc / len(x)
    u, d, vt = np.linalg.svd(cov)
    s_fix = np.ones(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s_fix[2] = -1
    r = u @ np.diag(s_fix) @ vt
    s = float(d @ s_fix / (xc ** 2).sum(1).mean()) if with_scale else 1.0
    return s, r, my - s * r @ mx


def stats(e):
    if len(e) == 0:
        return None, None, None, None
    return float(np.sqrt(np.mean(e ** 2))), float(np.mean(e)), float(np.median(e)), float(np.max(e))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("est")
    ap.add_argument("gt")
    ap.add_argument("--align", choices=["se3", "sim3", "none"], default="se3")
    ap.add_argument("--rte-delta", type=int, default=6)
    ap.add_argument("--max-gt-gap-ms", type=float, default=110.0)
    args = ap.parse_args()

    t_e, p_e, q_e = load(args.est)
    t_g, p_g, q_g = load(args.gt)
    keep, j, a = associate(t_e, t_g, int(args.max_gt_gap_ms * 1e6))
    pg = (1 - a)[:, None] * p_g[j] + a[:, None] * p_g[j + 1]
    qg = slerp(q_g[j], q_g[j + 1], a)
    pe, qe = p_e[keep], q_e[keep]
    if len(keep) < 2:
        sys.exit(f"only {len(keep)} associated poses")

    if args.align == "none":
        s, r, t = 1.0, np.eye(3), np.zeros(3)
    else:
        s, r, t = umeyama(pe, pg, args.align == "sim3")
    ate = np.linalg.norm(pg - (s * pe @ r.T + t), axis=1)

    # RTE over estimate-index distance delta, both ends associated.
    pos = {int(k): i for i, k in enumerate(keep)}
    i0 = [i for i, k in enumerate(keep) if int(k) + args.rte_delta in pos]
    i1 = [pos[int(keep[i]) + args.rte_delta] for i in i0]
    rte = np.zeros(0)
    if i0:
        i0, i1 = np.asarray(i0), np.asarray(i1)
        re, rg = quat_to_matrix(qe), quat_to_matrix(qg)
        # t_rel = R_i^T (p_j - p_i); the error norm is |t_rel_est - t_rel_gt|.
        t_rel_e = s * np.einsum("nji,nj->ni", re[i0], pe[i1] - pe[i0])
        t_rel_g = np.einsum("nji,nj->ni", rg[i0], pg[i1] - pg[i0])
        rte = np.linalg.norm(t_rel_e - t_rel_g, axis=1)

    ate_s, rte_s = stats(ate), stats(rte)
    out = {
        "ate_rmse_m": ate_s[0], "ate_mean_m": ate_s[1], "ate_median_m": ate_s[2], "ate_max_m": ate_s[3],
        "rte_rmse_m": rte_s[0], "rte_mean_m": rte_s[1], "rte_median_m": rte_s[2], "rte_max_m": rte_s[3],
        "n": int(len(keep)), "n_rte": int(len(rte)), "scale": s, "align": args.align,
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
