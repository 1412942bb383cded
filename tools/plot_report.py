#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Figures and an HTML report for `vkvio run` directories (run by `vkvio report`).

usage: plot_report.py --out DIR RUN_DIR [RUN_DIR ...]

Each RUN_DIR holds summary.json, frames.csv, trajectory.csv and optionally groundtruth.csv
(docs/file_formats.md). Writes to DIR:
  trajectory_<run>.png   estimate (SE(3)-aligned) against ground truth: top view and x/y/z over time
  frontend_<run>.png     per-frame frontend time stacked by stage, 50-frame rolling mean (paper Fig. 7)
  stages.png             mean per-stage frontend time per run, ordered by pixels per frame (Fig. 6)
  timing.png             FE, BE and E2E per frame of every run (Fig. 9)
  report.html            the runs' table (Table III columns) and the figures
"""
import argparse
import html
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import eval_check  # noqa: E402  (its loader, association and Umeyama)

STAGES = [("pyramid_ms", "pyramid"), ("tracking_ms", "tracking"), ("detection_ms", "detection"),
          ("matching_ms", "matching")]
STAGE_COLORS = ["#4C72B0", "#55A868", "#C44E52", "#8172B2"]
ROLLING = 50
DPI = 110


class Run:
    def __init__(self, path):
        self.path = path
        with open(os.path.join(path, "summary.json")) as f:
            self.summary = json.load(f)
        for key in ("dataset", "frontend"):
            if not isinstance(self.summary.get(key), str):
                sys.exit(f"{path}/summary.json: '{key}' must be a string")
        self.dataset = self.summary["dataset"]
        self.frontend = self.summary["frontend"]
        self.preset = self.summary.get("preset") or "default"
        self.label = f"{self.dataset} {self.frontend}" + ("" if self.preset == "default" else f" {self.preset}")
        self.frames = read_frames(os.path.join(path, "frames.csv"))

    def timing(self, key):
        return (self.summary.get("timing_ms") or {}).get(key) or {}


# frames.csv columns that hold words, not numbers (the frame's health state).
TEXT_FRAME_COLUMNS = {"state"}


def read_frames(path):
    """frames.csv as a dict of column → float array (empty cells are NaN)."""
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip() and not line.startswith("#")]
    cols = {}
    for i, name in enumerate(header):
        if name in TEXT_FRAME_COLUMNS:
            cols[name] = [r[i] if i < len(r) else "" for r in rows]
            continue
        try:
            cols[name] = np.array([float(r[i]) if r[i] != "" else np.nan for r in rows], dtype=float)
        except (IndexError, ValueError) as e:
            sys.exit(f"{path}: column '{name}': {e}")
    return cols


def rolling_mean(x, window, centered=False):
    """Mean over the last `window` values (or a centred window), ignoring NaN; same length as x."""
    x = np.asarray(x, dtype=float)
    valid = np.isfinite(x)
    c = np.concatenate([[0.0], np.cumsum(np.where(valid, x, 0.0))])
    n = np.concatenate([[0], np.cumsum(valid)])
    idx = np.arange(len(x))
    if centered:
        lo = np.clip(idx - window // 2, 0, len(x))
        hi = np.clip(idx + (window - window // 2), 0, len(x))
    else:
        lo = np.clip(idx - window + 1, 0, len(x))
        hi = idx + 1
    cnt = n[hi] - n[lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(cnt > 0, (c[hi] - c[lo]) / np.maximum(cnt, 1), np.nan)


def safe_name(label, used):
    base = re.sub(r"[^A-Za-z0-9_.-]+", "_", label).strip("_") or "run"
    name, k = base, 2
    while name in used:
        name, k = f"{base}_{k}", k + 1
    used.add(name)
    return name


def frame_time_s(frames):
    t = frames["t_ns"]
    return (t - t[0]) * 1e-9


def plot_trajectory(run, out_png):
    est_path = os.path.join(run.path, "trajectory.csv")
    gt_path = os.path.join(run.path, "groundtruth.csv")
    if not os.path.isfile(est_path):
        return None
    t_e, p_e, _ = eval_check.load(est_path)
    have_gt = os.path.isfile(gt_path)
    aligned, note = p_e, "not aligned (no ground truth)"
    if have_gt:
        t_g, p_g, _ = eval_check.load(gt_path)
        keep, j, a = eval_check.associate(t_e, t_g, 110_000_000)
        if len(keep) >= 3:
            pg = (1 - a)[:, None] * p_g[j] + a[:, None] * p_g[j + 1]
            s, r, t = eval_check.umeyama(p_e[keep], pg, False)
            aligned = p_e @ r.T + t
            note = "SE(3)-aligned to ground truth"
        # Ground truth often spans the whole sequence; draw only the part the run covers.
        span = (t_g >= t_e[0] - 100_000_000) & (t_g <= t_e[-1] + 100_000_000)
        if span.sum() >= 2:
            t_g, p_g = t_g[span], p_g[span]
    t0 = min(t_e[0], t_g[0]) if have_gt else t_e[0]

    fig = plt.figure(figsize=(13, 6.5))
    top = fig.add_subplot(1, 2, 1)
    if have_gt:
        top.plot(p_g[:, 0], p_g[:, 1], color="0.3", lw=2.0, label="ground truth")
    top.plot(aligned[:, 0], aligned[:, 1], color="#C44E52", lw=1.2, label=f"estimate ({run.frontend})")
    top.plot(aligned[0, 0], aligned[0, 1], "o", color="#C44E52", ms=6, label="start")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.grid(alpha=0.3)
    top.legend(loc="best")
    ate = run.summary.get("ate_rmse_m")
    title = f"{run.label}: top view, {note}"
    if ate is not None:
        title += f"\nATE RMSE {ate:.4f} m"  # 0.1 mm: short EuRoC runs differ below a millimetre
    top.set_title(title)
    for k, axis in enumerate("xyz"):
        ax = fig.add_subplot(3, 2, 2 * (k + 1))
        if have_gt:
            ax.plot((t_g - t0) * 1e-9, p_g[:, k], color="0.3", lw=2.0, label="ground truth")
        ax.plot((t_e - t0) * 1e-9, aligned[:, k], color="#C44E52", lw=1.2, label="estimate")
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(loc="best", fontsize="small")
            ax.set_title("position per axis")
        if k == 2:
            ax.set_xlabel("time [s]")
        else:
            ax.tick_params(labelbottom=False)
    fig.tight_layout()
    fig.savefig(out_png, dpi=DPI)
    plt.close(fig)
    return out_png


def plot_frontend_stages(run, out_png, y_max):
    """Paper Fig. 7: stacked centred 50-frame rolling means of the stages, raw per-frame FE drawn thin."""
    f = run.frames
    if f is None or len(f["t_ns"]) == 0:
        return None
    t = frame_time_s(f)
    layers = [np.nan_to_num(rolling_mean(f[col], ROLLING, centered=True)) for col, _ in STAGES]
    fig, ax = plt.subplots(figsize=(11, 4.6))
    ax.stackplot(t, layers, labels=[name for _, name in STAGES], colors=STAGE_COLORS, alpha=0.85)
    ax.plot(t, f["frontend_ms"], color="black", lw=0.5, alpha=0.45, label="frontend per frame (host wall-clock)")
    ax.set_xlabel("time since first frame [s]")
    ax.set_ylabel("frontend time per frame [ms]")
    fe = run.timing("frontend")
    stage_src = "host stage timers" if run.frontend == "cpu" else "GPU timestamps"
    title = f"{run.label}: frontend time per frame, stages stacked ({ROLLING}-frame centred rolling mean, {stage_src})"
    if fe.get("mean") is not None:
        title += f"\nFE {fe['mean']:.2f} ± {fe['std']:.2f} ms, p99 {fe['p99']:.2f} ms"
    ax.set_title(title, fontsize="medium")
    ax.set_xlim(t[0], t[-1] if len(t) > 1 else t[0] + 1)
    ax.set_ylim(0, y_max)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=5, fontsize="small", frameon=False)
    fig.tight_layout()
    fig.savefig(out_png, dpi=DPI)
    plt.close(fig)
    return out_png


def stage_means(run):
    """Mean of each stage over the run's frames (from frames.csv, else summary.json)."""
    out = []
    for col, name in STAGES:
        if run.frames is not None and col in run.frames and np.isfinite(run.frames[col]).any():
            out.append(float(np.nanmean(run.frames[col])))
        else:
            out.append(float(run.timing(name).get("mean") or 0.0))
    return out


def plot_stage_bars(runs, out_png):
    """Paper Fig. 6: stacked per-stage bars, one per run, datasets ordered by pixels per frame."""
    order = sorted(runs, key=lambda r: (r.summary.get("pixels_per_frame") or 0, r.dataset, r.frontend != "cpu",
                                        r.frontend, r.preset))
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(order) + 2), 4.8))
    x, labels, pos, prev_ds = [], [], 0.0, None
    for r in order:
        if prev_ds is not None and r.dataset != prev_ds:
            pos += 0.6  # gap between datasets
        x.append(pos)
        mpix = (r.summary.get("pixels_per_frame") or 0) / 1e6
        labels.append(f"{r.dataset}\n{r.frontend}" + ("" if r.preset == "default" else f" {r.preset}") +
                      (f"\n{mpix:.2f} MP" if mpix else ""))
        pos += 1.0
        prev_ds = r.dataset
    bottoms = np.zeros(len(order))
    means = np.array([stage_means(r) for r in order])  # runs × stages
    for k, (_, name) in enumerate(STAGES):
        ax.bar(x, means[:, k], bottom=bottoms, width=0.8, color=STAGE_COLORS[k], label=name)
        bottoms += means[:, k]
    for xi, total in zip(x, bottoms):
        ax.text(xi, total, f"{total:.2f}", ha="center", va="bottom", fontsize="small")
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize="small")
    ax.set_ylabel("mean stage time per frame [ms]")
    ax.set_title("Frontend time per stage (sequences ordered by pixels per frame)")
    ax.set_ylim(0, max(1e-3, bottoms.max()) * 1.15)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    fig.savefig(out_png, dpi=DPI)
    plt.close(fig)
    return out_png


def plot_timing(runs, out_png):
    """Paper Fig. 9: E2E, FE and BE per frame, raw shaded under a centred 50-frame rolling mean."""
    with_frames = [r for r in runs if r.frames is not None and len(r.frames["t_ns"]) > 0]
    if not with_frames:
        return None
    fig, axes = plt.subplots(3, 1, figsize=(11, 8.5), sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (col, name) in zip(axes, [("e2e_ms", "end-to-end (E2E)"), ("frontend_ms", "frontend (FE)"),
                                       ("backend_ms", "backend (BE)")]):
        for i, r in enumerate(with_frames):
            c = colors[i % len(colors)]
            y = r.frames[col]
            idx = np.arange(len(y))
            ax.plot(idx, y, color=c, lw=0.6, alpha=0.25)
            note = f"mean {np.nanmean(y):.2f} ms" if np.isfinite(y).any() else "not measured"
            ax.plot(idx, rolling_mean(y, ROLLING, centered=True), color=c, lw=1.6, label=f"{r.label} ({note})")
        ax.set_ylabel(f"{name} [ms]")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize="small")
    axes[0].set_title(f"Per-frame times (raw shaded, {ROLLING}-frame centred rolling mean)")
    axes[-1].set_xlabel("frame index")
    fig.tight_layout()
    fig.savefig(out_png, dpi=DPI)
    plt.close(fig)
    return out_png


def table_rows(runs):
    """Table III columns per run, speedups against the CPU-frontend run of the same dataset."""
    rows = []
    for r in runs:
        base = [b for b in runs if b.dataset == r.dataset and b.frontend == "cpu" and b.preset == r.preset] or \
               [b for b in runs if b.dataset == r.dataset and b.frontend == "cpu" and b.preset == "default"]
        base = base[0] if base and base[0] is not r else None

        def speedup(key):
            if base is None:
                return None
            num, den = base.timing(key).get("mean"), r.timing(key).get("mean")
            return num / den if num and den else None

        rows.append({"run": r, "fe_speedup": speedup("frontend"), "e2e_speedup": speedup("e2e")})
    return rows


def fmt_ms(stats):
    if stats.get("mean") is None:
        return "–"
    return f"{stats['mean']:.2f} ± {stats['std']:.2f}"


def fmt_num(x, spec):
    return "–" if x is None else format(x, spec)


def write_html(out_dir, runs, figures):
    rows = table_rows(runs)
    head = ["Sequence", "Frontend", "Preset", "Device", "Frames", "FPS", "FE [ms]", "FE spd.", "BE [ms]", "E2E [ms]",
            "E2E spd.", "p99 E2E [ms]", "ATE [m]", "RTE [m]"]
    lines = ["<!DOCTYPE html>", "<html><head><meta charset='utf-8'><title>VkVIO report</title>",
             "<style>body{font-family:sans-serif;margin:24px;max-width:1400px}"
             "table{border-collapse:collapse;margin:12px 0}th,td{border:1px solid #bbb;padding:4px 8px;"
             "text-align:right}th{background:#eee}td.l{text-align:left}img{max-width:100%;margin:8px 0;"
             "border:1px solid #ddd}p.note{color:#555;font-size:90%}</style></head><body>",
             "<h1>VkVIO report</h1>", "<h2>Runs</h2>", "<table><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for row in rows:
        r = row["run"]
        s = r.summary
        cells = [("l", r.dataset), ("l", r.frontend), ("l", r.preset), ("l", s.get("device") or ""),
                 ("", str(s.get("frames", ""))), ("", fmt_num(s.get("fps"), ".0f")),
                 ("", fmt_ms(r.timing("frontend"))),
                 ("", "–" if row["fe_speedup"] is None else f"{row['fe_speedup']:.1f}×"),
                 ("", fmt_ms(r.timing("backend"))), ("", fmt_ms(r.timing("e2e"))),
                 ("", "–" if row["e2e_speedup"] is None else f"{row['e2e_speedup']:.1f}×"),
                 ("", fmt_num(r.timing("e2e").get("p99"), ".2f")),
                 ("", fmt_num(s.get("ate_rmse_m"), ".4f")), ("", fmt_num(s.get("rte_rmse_m"), ".4f"))]
        lines.append("<tr>" + "".join(f"<td class='{c}'>{html.escape(v)}</td>" for c, v in cells) + "</tr>")
    lines.append("</table>")
    lines.append("<p class='note'>FE/BE/E2E: host wall-clock time per frame, mean ± standard deviation. "
                 "Spd.: speedup of the mean against the CPU-frontend run of the same sequence. "
                 "p99: 99th-percentile E2E frame time. FPS: frames / wall time. "
                 "ATE: RMSE after SE(3) alignment; RTE: RMSE of the relative translation error over Δ = 6 frames."
                 "</p>")
    for title, png in figures:
        if png:
            lines.append(f"<h2>{html.escape(title)}</h2><img src='{html.escape(os.path.basename(png))}' "
                         f"alt='{html.escape(title)}'>")
    lines.append("</body></html>")
    path = os.path.join(out_dir, "report.html")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("runs", nargs="+", help="run directories")
    args = ap.parse_args()
    for d in args.runs:
        if not os.path.isfile(os.path.join(d, "summary.json")):
            sys.exit(f"{d}: not a run directory (no summary.json)")
    runs = [Run(d) for d in args.runs]
    os.makedirs(args.out, exist_ok=True)

    used = set()
    names = [safe_name(r.label, used) for r in runs]
    # One y scale for the Fig. 7 panels of a sequence, so its CPU and GPU runs compare at a glance.
    y_max = {}
    for r in runs:
        if r.frames is not None and np.isfinite(r.frames["frontend_ms"]).any():
            top = 1.1 * float(np.nanpercentile(r.frames["frontend_ms"], 99.5))
            y_max[r.dataset] = max(y_max.get(r.dataset, 0.0), top)
    figures = [("Frontend time per stage (paper Fig. 6)", plot_stage_bars(runs, os.path.join(args.out, "stages.png"))),
               ("FE, BE and E2E per frame (paper Fig. 9)", plot_timing(runs, os.path.join(args.out, "timing.png")))]
    for r, n in zip(runs, names):
        figures.append((f"{r.label}: frontend stages per frame (paper Fig. 7)",
                        plot_frontend_stages(r, os.path.join(args.out, f"frontend_{n}.png"), y_max.get(r.dataset, 1.0))))
    for r, n in zip(runs, names):
        figures.append((f"{r.label}: trajectory", plot_trajectory(r, os.path.join(args.out, f"trajectory_{n}.png"))))
    path = write_html(args.out, runs, figures)
    print(f"wrote {path} and {sum(1 for _, p in figures if p)} figures")


if __name__ == "__main__":
    main()
