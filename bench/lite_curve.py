#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The lite preset's trade-off curve (issue 20 item 4): one `vkvio bench --frontends cpu` per point
of a curve on the same sequence, synchronous (E2E = FE + BE), each point a config file made from
a base config and the point's overrides. With --repeats N the points run interleaved N times
(A B C A B C ...), so that a change of the machine's load is spread over all of them; the table
gives per point the accuracy (the same every repeat: the CPU run is deterministic), the median
over the repeats of FE/BE/E2E means and of the vkvio process's CPU time per frame (user + sys of
the child, PNG decoding included: it is the same for every point of a curve), the cam0 points and
window observations of all cameras (what the backend's cost scales with), and the load average at the start.

    python3 bench/lite_curve.py build/apps/vkvio SEQ --out OUT --repeats 2 [--decode-cpu-ms 9.0] \
        default=optical_flow_detection_grid_size:50 cell64=optical_flow_detection_grid_size:64 ...

A point is NAME=KEY:VALUE[,KEY:VALUE...]; KEY is a Basalt config key without "config." (for
example optical_flow_detection_grid_size, optical_flow_max_iterations, optical_flow_levels,
optical_flow_detection_num_points_cell, optical_flow_detection_min_threshold, vio_max_kfs).
The base config is data/config/upstream/basalt_euroc_config.json unless --config says otherwise.
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
# The table's names of the usual knobs (the key itself for any other).
SHORT = {
    "config.optical_flow_detection_grid_size": "cell px",
    "config.optical_flow_detection_num_points_cell": "points/cell",
    "config.optical_flow_detection_min_threshold": "FAST min",
    "config.optical_flow_max_iterations": "KLT its",
    "config.optical_flow_levels": "levels",
    "config.vio_max_kfs": "kfs",
}


def parse_point(text):
    name, _, overrides = text.partition("=")
    if not name or not overrides:
        raise SystemExit(f"error: point '{text}': expected NAME=KEY:VALUE[,KEY:VALUE...]")
    values = {}
    for item in overrides.split(","):
        key, _, value = item.partition(":")
        if not key or not value:
            raise SystemExit(f"error: point '{text}': '{item}' is not KEY:VALUE")
        values["config." + key] = json.loads(value)
    return name, values


def write_config(base_path, overrides, path):
    with open(base_path) as f:
        config = json.load(f)
    if "value0" not in config:
        raise SystemExit(f"error: {base_path}: no top-level 'value0' (not a Basalt config)")
    config["value0"].update(overrides)
    with open(path + ".tmp", "w") as f:
        json.dump(config, f, indent=1)
    os.replace(path + ".tmp", path)


def children_cpu_s():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_point(vkvio, seq, config, out, max_frames):
    cmd = [vkvio, "bench", seq, "--calib", os.path.join(seq, "calib.json"), "--config", config,
           "--frontends", "cpu", "--out", out]
    if max_frames > 0:
        cmd += ["--max-frames", str(max_frames)]
    load = os.getloadavg()[0]
    before = children_cpu_s()
    status = subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode
    if status != 0:
        raise SystemExit(f"error: {config}: vkvio bench exited with status {status} (its run folder: {out})")
    cpu_s = children_cpu_s() - before
    runs = [d for d in os.listdir(out) if os.path.isfile(os.path.join(out, d, "summary.json"))]
    if len(runs) != 1:
        raise SystemExit(f"error: {out}: expected one run directory with a summary.json, found {len(runs)}")
    with open(os.path.join(out, runs[0], "summary.json")) as f:
        summary = json.load(f)
    if summary.get("ate_rmse_m") is None:
        raise SystemExit(f"error: {out}: the run has no ATE (does {seq} have ground truth?)")
    cam0 = summary["extra"]["cameras"][0]
    timing = summary["timing_ms"]
    return {
        "ate_m": summary["ate_rmse_m"], "rte_m": summary["rte_rmse_m"], "frames": summary["frames"],
        "fe_ms": timing["frontend"]["mean"], "be_ms": timing["backend"]["mean"], "e2e_ms": timing["e2e"]["mean"],
        "cpu_ms_per_frame": 1000.0 * cpu_s / max(summary["frames"], 1), "load": load,
        "points": cam0["frontend_points_mean"],
        "observations": sum(c["window_observations_mean"] for c in summary["extra"]["cameras"]),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("vkvio", help="the vkvio binary (build/apps/vkvio)")
    parser.add_argument("seq", help="the sequence (EuRoC folder with calib.json, e.g. from vkvio simulate)")
    parser.add_argument("points", nargs="+", help="NAME=KEY:VALUE[,KEY:VALUE...]; the first is the reference")
    parser.add_argument("--out", required=True, help="output folder (configs, runs, curve.json, curve.txt)")
    parser.add_argument("--config", default=os.path.join(ROOT, "data/config/upstream/basalt_euroc_config.json"))
    parser.add_argument("--repeats", type=int, default=1, help="interleaved repeats of the whole curve")
    parser.add_argument("--max-frames", type=int, default=0, help="at most this many frames per run (0: all)")
    parser.add_argument("--decode-cpu-ms", type=float, default=0.0,
                        help="CPU time of decoding one frame (bench/decode_bench on SEQ), taken off the CPU column")
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error(f"--repeats {args.repeats}: must be at least 1")
    points = [parse_point(p) for p in args.points]
    os.makedirs(os.path.join(args.out, "configs"), exist_ok=True)
    for name, overrides in points:
        write_config(args.config, overrides, os.path.join(args.out, "configs", name + ".json"))
    results = {name: [] for name, _ in points}
    for r in range(args.repeats):
        for name, _ in points:
            config = os.path.join(args.out, "configs", name + ".json")
            out = os.path.join(args.out, "runs", f"{name}_r{r}")
            run = run_point(args.vkvio, args.seq, config, out, args.max_frames)
            run["cpu_ms_per_frame"] -= args.decode_cpu_ms
            print(f"[{r + 1}/{args.repeats}] {name}: ATE {run['ate_m']:.4f} m, E2E {run['e2e_ms']:.2f} ms, "
                  f"CPU {run['cpu_ms_per_frame']:.2f} ms/frame, load {run['load']:.1f}", file=sys.stderr, flush=True)
            results[name].append(run)

    table, summary = make_table(points, results, args.decode_cpu_ms)
    sys.stdout.write(table)
    write_atomically(os.path.join(args.out, "curve.txt"), table)
    write_atomically(os.path.join(args.out, "curve.json"),
                     json.dumps({"seq": os.path.abspath(args.seq), "repeats": args.repeats,
                                 "decode_cpu_ms": args.decode_cpu_ms, "points": summary}, indent=1))


def write_atomically(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def make_table(points, results, decode_cpu_ms):
    """The curve as a Markdown table (the first point is the reference) and as a dict for curve.json."""
    reference = results[points[0][0]]
    ref_ate, ref_e2e = reference[0]["ate_m"], statistics.median(r["e2e_ms"] for r in reference)
    ref_cpu = statistics.median(r["cpu_ms_per_frame"] for r in reference)
    cpu_name = "CPU ms/frame" + (f" (less {decode_cpu_ms:g} ms decoding)" if decode_cpu_ms else "")
    header = ("| point | overrides | cam0 points | window obs | ATE [m] (× ref) | RTE [m] | FE / BE / E2E [ms] "
              f"(× ref E2E) | {cpu_name} (× ref) | load |")
    lines = [header, "|" + "---|" * 9]
    summary = {}
    for name, overrides in points:
        runs = results[name]
        ates = {round(r["ate_m"], 9) for r in runs}
        if len(ates) != 1:
            print(f"warning: {name}: ATE differs between repeats ({sorted(ates)}): the run is not deterministic",
                  file=sys.stderr)
        med = {k: statistics.median(r[k] for r in runs) for k in ("fe_ms", "be_ms", "e2e_ms", "cpu_ms_per_frame")}
        first = runs[0]
        summary[name] = {"overrides": overrides, "runs": runs, "median": med}
        shown = ", ".join(f"{SHORT.get(k, k)} {v}" for k, v in overrides.items())
        loads = "–".join(f"{x:.0f}" for x in (min(r["load"] for r in runs), max(r["load"] for r in runs)))
        lines.append(f"| {name} | {shown} | {first['points']:.0f} | {first['observations']:.0f} | "
                     f"{first['ate_m']:.4f} ({first['ate_m'] / ref_ate:.2f}×) | {first['rte_m']:.4f} | "
                     f"{med['fe_ms']:.2f} / {med['be_ms']:.2f} / {med['e2e_ms']:.2f} "
                     f"({med['e2e_ms'] / ref_e2e:.2f}×) | {med['cpu_ms_per_frame']:.2f} "
                     f"({med['cpu_ms_per_frame'] / ref_cpu:.2f}×) | {loads} |")
    return "\n".join(lines) + "\n", summary


if __name__ == "__main__":
    main()
