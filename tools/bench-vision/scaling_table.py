#!/usr/bin/env python3
"""The detection-scaling table of docs/benchmarks.md from esm-bench-vision's CSV output:

    build/bin/esm-bench-vision --benchmark_filter='BM_Detect|BM_CornerFeatures' --benchmark_repetitions=5 \\
        --benchmark_report_aggregates_only=true --benchmark_enable_random_interleaving=true \\
        --benchmark_min_time=0.3 --benchmark_format=csv > scaling.csv
    python3 tools/bench-vision/scaling_table.py scaling.csv

One row per image size, tag count and detector thread count: the medians of raw detection and of the
pipeline (wall, and the whole process's CPU), and pipeline / raw; beside them the pipeline's own work
alone (BM_CornerFeatures, CPU), which gives the ratio without the two runs' noise. Then the scaling with pixels (a
least-squares line through the one-tag cells, ms per megapixel) and with tags (the slope from 1 to 16
tags at each size, ms per tag)."""
import csv
import re
import sys

NAME = re.compile(r"BM_Detect/width:(\d+)/tags:(\d+)/threads:(\d+)/pipeline:(\d)/.*_median")
OWN = re.compile(r"BM_CornerFeatures/width:(\d+)/tags:(\d+)_median")


def read(path):
    cells, own = {}, {}
    with open(path) as f:
        lines = [line for line in f if line.startswith(("name,", '"BM_'))]
    for row in csv.DictReader(lines):
        if m := NAME.fullmatch(row["name"]):
            width, tags, threads, pipeline = map(int, m.groups())
            mpx = float(row["megapixels"])
            cells[(width, tags, threads, pipeline)] = (float(row["real_time"]), float(row["cpu_time"]), mpx)
        elif m := OWN.fullmatch(row["name"]):
            own[tuple(map(int, m.groups()))] = float(row["cpu_time"]) * 1e-3  # us to ms
    return cells, own


def fit_line(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return slope, my - slope * mx


def main():
    cells, own = read(sys.argv[1])
    keys = sorted({k[:3] for k in cells})
    print("| image | tags | threads | raw wall | pipeline wall | ratio | raw CPU | pipeline CPU | ratio "
          "| corner_features | 1 + features / raw wall |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for width, tags, threads in keys:
        raw, pipe = cells.get((width, tags, threads, 0)), cells.get((width, tags, threads, 1))
        if not raw or not pipe:
            continue
        height = round(raw[2] * 1e6 / width)
        features = own.get((width, tags))
        added = f"| {features * 1e3:.1f} us | {1 + features / raw[0]:.3f} |" if features is not None else "| | |"
        print(f"| {width}x{height} | {tags} | {threads} | {raw[0]:.2f} ms | {pipe[0]:.2f} ms | {pipe[0] / raw[0]:.2f} "
              f"| {raw[1]:.2f} ms | {pipe[1]:.2f} ms | {pipe[1] / raw[1]:.2f} " + added)
    print()
    for threads in sorted({k[2] for k in keys}):
        one = [(cells[(w, 1, threads, 0)][2], cells[(w, 1, threads, 0)][0]) for w, t, th in keys
               if t == 1 and th == threads and (w, 1, threads, 0) in cells]
        if len(one) >= 2:
            slope, offset = fit_line([p for p, _ in one], [ms for _, ms in one])
            print(f"raw, {threads} thread(s), 1 tag: {slope:.2f} ms per megapixel + {offset:.2f} ms")
        for width in sorted({k[0] for k in keys}):
            a, b = cells.get((width, 1, threads, 0)), cells.get((width, 16, threads, 0))
            if a and b:
                print(f"raw, {threads} thread(s), {width} wide: {(b[0] - a[0]) / 15:.3f} ms per tag (1 to 16 tags)")


if __name__ == "__main__":
    main()
