#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""What `vkvio run --view` costs the run (issue 21: at most 5 %). Runs one dataset as fast as
possible, alternating: plain; with --view and no client; with --view and a Foxglove client
subscribed to every channel (images included) reading on a thread of this script (so that its
CPU time is not counted as vkvio's: only children's are). Prints per mode the
median wall time of the run (summary.json wall_time_s), the vkvio process's CPU time (user +
sys, which holds the viewer thread's work) and FE/BE means, and the ratios to plain.

    python3 bench/viewer_overhead.py build/apps/vkvio DATASET CALIB [--repeats 3] [--sync]
"""
import argparse
import json
import queue
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import threading

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "viewer"))
from viewer_client import FoxgloveClient, Viewer  # noqa: E402


def consume(port, counts):
    """A client as Foxglove Studio is one: subscribes to all and reads until the server goes."""
    client = FoxgloveClient(port)
    client.subscribe(*client.channels)
    n = 0
    try:
        while True:
            client.receive(deadline_s=60)
            n += 1
    except Exception:
        pass
    counts.put(n)


def one_run(app, dataset, calib, mode, extra):
    out = tempfile.mkdtemp(prefix="viewer_overhead_")
    args = [app, "run", dataset, "--calib", calib, "--out", out, *extra]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    messages = 0
    if mode == "plain":
        subprocess.run(args, check=True, capture_output=True)
    else:
        viewer = Viewer(args + ["--view", "0"])
        if mode == "client":
            counts = queue.Queue()
            reader = threading.Thread(target=consume, args=(viewer.port, counts))
            reader.start()
        rc, _, err = viewer.wait(600)
        assert rc == 0, err
        if mode == "client":
            reader.join(30)
            messages = counts.get(timeout=5)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    summary = json.load(open(os.path.join(out, "summary.json")))
    timing = summary["timing_ms"]
    return {
        "wall_s": summary["wall_time_s"],
        "cpu_s": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
        "fe_ms": timing["frontend"]["mean"],
        "be_ms": timing["backend"]["mean"],
        "messages": messages,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("app")
    parser.add_argument("dataset")
    parser.add_argument("calib")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sync", action="store_true", help="pass --sync (one thread: less noise)")
    args = parser.parse_args()
    extra = ["--sync"] if args.sync else []
    modes = ["plain", "view", "client"]
    results = {m: [] for m in modes}
    for r in range(args.repeats):
        for m in modes:  # alternating, so that a change in the machine's load hits every mode alike
            results[m].append(one_run(args.app, args.dataset, args.calib, m, extra))
            print(f"repeat {r + 1} {m}: {results[m][-1]}", file=sys.stderr)
    med = {m: {k: statistics.median(x[k] for x in results[m]) for k in results[m][0]} for m in modes}
    print(f"{'mode':8} {'wall s':>8} {'cpu s':>8} {'FE ms':>7} {'BE ms':>7} {'msgs':>6}  wall/plain cpu/plain")
    for m in modes:
        v = med[m]
        print(f"{m:8} {v['wall_s']:8.3f} {v['cpu_s']:8.3f} {v['fe_ms']:7.2f} {v['be_ms']:7.2f} {v['messages']:6.0f}  "
              f"{v['wall_s'] / med['plain']['wall_s']:9.3f} {v['cpu_s'] / med['plain']['cpu_s']:9.3f}")


if __name__ == "__main__":
    main()
