#!/usr/bin/env python3
"""Timing of a run from its CSV export (esm-log2csv): the latency from an image's exposure (its
utime) to the publication of the first twist computed from it, and the controller's tick period
(differences of the twists' utimes, stamped by the controller as it publishes), its jitter
|period - nominal| and its deadline misses. Percentiles are nearest-rank."""
import argparse
import csv
import math
import sys
from pathlib import Path

MOTION_OR_ZERO_FROM_FEATURES = {0, 1, 2, 5, 6, 7, 8, 9, 10}


def percentile(values, p):
    ordered = sorted(values)
    return ordered[max(0, math.ceil(p / 100 * len(ordered)) - 1)]


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--csv", required=True)
    parser.add_argument("--skip", type=float, default=1.0, help="seconds at the start to leave out (start-up)")
    a = parser.parse_args(argv)
    with open(Path(a.csv) / "TWIST.csv") as f:
        twists = list(csv.DictReader(f))
    with open(Path(a.csv) / "CONTROLLER_STATUS.csv") as f:
        statuses = list(csv.DictReader(f))
    with open(Path(a.csv) / "FEATURES.csv") as f:
        logged_at = {(r["seq"], r["utime"]): int(r["log_utime"]) for r in csv.DictReader(f)}
    t0 = int(twists[0]["utime"]) + int(a.skip * 1e6)
    twists = [t for t in twists if int(t["utime"]) >= t0]
    nominal = float(statuses[-1]["period_nominal"])

    latency, vision, control, seen = [], [], [], set()
    for t in twists:
        key = (t["features_seq"], t["features_utime"])
        if int(t["features_seq"]) < 0 or key in seen or int(t["status"]) not in MOTION_OR_ZERO_FROM_FEATURES:
            continue
        seen.add(key)
        latency.append((int(t["utime"]) - int(t["features_utime"])) * 1e-3)
        if key in logged_at:
            vision.append((logged_at[key] - int(t["features_utime"])) * 1e-3)
            control.append((int(t["utime"]) - logged_at[key]) * 1e-3)
    # Compares the controller's clock with the logger's: meaningful only when they are one clock (one
    # machine, or namespaces of one kernel), where it is what the bus alone adds to a twist.
    bus = [(int(t["log_utime"]) - int(t["utime"])) * 1e-3 for t in twists]
    periods = [(int(b["utime"]) - int(a_["utime"])) * 1e-6 for a_, b in zip(twists, twists[1:])]
    jitter = [abs(p - nominal) * 1e6 for p in periods]
    last = statuses[-1]
    misses, ticks = int(last["deadline_misses"]), int(last["ticks"])
    print(f"images: {len(latency)}, ticks: {len(periods) + 1} (nominal period {nominal * 1e3:g} ms)")
    print(f"latency image utime -> twist publish: p50 {percentile(latency, 50):.2f} ms, "
          f"p99 {percentile(latency, 99):.2f} ms, max {max(latency):.2f} ms")
    print(f"  of which image utime -> features received by the logger (render, detect, send): "
          f"p50 {percentile(vision, 50):.2f} ms, p99 {percentile(vision, 99):.2f} ms")
    print(f"  and features received -> twist published (wait for the tick, step, send): "
          f"p50 {percentile(control, 50):.2f} ms, p99 {percentile(control, 99):.2f} ms")
    print(f"twist published -> received by the logger (the bus, one hop; same clock needed): "
          f"p50 {percentile(bus, 50):.3f} ms, p99 {percentile(bus, 99):.3f} ms")
    windows = [float(s_["jitter_p99"]) * 1e6 for s_ in statuses if int(s_["ticks"]) > 1]
    print(f"period: mean {sum(periods) / len(periods) * 1e3:.4f} ms; jitter |period - nominal|: "
          f"p50 {percentile(jitter, 50):.0f} us, p99 {percentile(jitter, 99):.0f} us, max {max(jitter):.0f} us")
    print(f"controller's own 100 ms windows: jitter p99 median {percentile(windows, 50):.0f} us, "
          f"worst window {max(windows):.0f} us")
    print(f"deadline misses: {misses} of {ticks} ticks ({100 * misses / ticks:.3f} %)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
