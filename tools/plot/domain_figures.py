#!/usr/bin/env python3
"""Plots and tables of the convergence-domain study (esm-experiment domain).

Reads DATA/domain_<sweep>_<condition>.csv (one row per sample and law) and the matching
.summary.csv (the Wilson intervals computed by esm-experiment), writes OUT/domain_<sweep>.png
(success rate against the initial angle or offset, one line per law, one panel per condition) and,
with --markdown, the tables of docs/convergence-domain.md.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SWEEPS = ["rz", "rotation", "translation", "combined"]
CONDITIONS = [("none", "no perturbation"), ("noise", "pixel noise 0.5 px"),
              ("depth", "depths x1.3"), ("focal", "focal length +5 %")]
HIGHLIGHT = {"pmj": "#d62728", "mjp": "#ff7f0e", "jp-current": "#1f77b4", "jp-desired": "#2ca02c"}
MARKERS = {"pmj": "o", "mjp": "s"}
OTHER_COLOURS = ["#7f7f7f", "#bcbd22", "#17becf", "#9467bd", "#8c564b", "#e377c2", "#393b79", "#637939"]
BINS = 10


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def x_value(sweep, row):
    if sweep == "translation":
        return float(row["translation"])
    return math.degrees(float(row["angle"]))


def binned_success(sweep, rows, law, edges):
    hits = [0] * BINS
    totals = [0] * BINS
    for row in rows:
        if row["law"] != law:
            continue
        x = x_value(sweep, row)
        i = min(BINS - 1, max(0, int((x - edges[0]) / (edges[-1] - edges[0]) * BINS)))
        totals[i] += 1
        hits[i] += int(row["converged"])
    return [100.0 * h / t if t else float("nan") for h, t in zip(hits, totals)]


def plot_sweep(sweep, data, out):
    available = [(c, title) for c, title in CONDITIONS if os.path.exists(f"{data}/domain_{sweep}_{c}.csv")]
    if not available:
        return None
    columns = 2 if len(available) > 1 else 1
    rows_of_panels = (len(available) + columns - 1) // columns
    fig, axes = plt.subplots(rows_of_panels, columns, figsize=(6.0 * columns + 2.0, 4.2 * rows_of_panels),
                             sharey=True, squeeze=False)
    for ax, (condition, title) in zip(axes.flat, available):
        rows = read_rows(f"{data}/domain_{sweep}_{condition}.csv")
        xs = [x_value(sweep, r) for r in rows]
        lo, hi = 0.0, max(xs) if xs else 1.0
        edges = [lo + (hi - lo) * i / BINS for i in range(BINS + 1)]
        centres = [(a + b) / 2 for a, b in zip(edges, edges[1:])]
        laws = list(dict.fromkeys(r["law"] for r in rows))
        others = [law for law in laws if law not in HIGHLIGHT]
        # The four laws of the paper's Figs. 2-5 are drawn last and thick, PMJ on top.
        for k, law in enumerate(others + [law for law in HIGHLIGHT if law in laws]):
            highlighted = law in HIGHLIGHT
            ax.plot(centres, binned_success(sweep, rows, law, edges), "-" if highlighted else "--",
                    color=HIGHLIGHT.get(law, OTHER_COLOURS[k % len(OTHER_COLOURS)]),
                    lw=2.6 if highlighted else 1.4, marker=MARKERS.get(law), markersize=6, label=law)
        ax.set_title(title)
        ax.set_xlabel("initial offset (m)" if sweep == "translation" else "initial rotation (deg)")
        ax.set_ylim(-3, 103)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(available):]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel("runs that converged (%)")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="center right", fontsize=9)
    fig.suptitle(f"Convergence domain, {sweep} sweep: success rate per bin of the initial "
                 f"{'offset' if sweep == 'translation' else 'rotation'} (640x480 camera, f = 600 px)")
    fig.tight_layout(rect=(0, 0, 1.0 - 1.6 / fig.get_figwidth(), 1))
    path = f"{out}/domain_{sweep}.png"
    fig.savefig(path, dpi=72)
    plt.close(fig)
    return path


def markdown(data):
    lines = []
    for sweep in SWEEPS:
        summaries = {}
        for condition, _ in CONDITIONS:
            path = f"{data}/domain_{sweep}_{condition}.summary.csv"
            if os.path.exists(path):
                summaries[condition] = {r["law"]: r for r in read_rows(path)}
        if not summaries:
            continue
        lines.append(f"### Sweep `{sweep}`\n")
        lines.append("Success rate in % with its 95 % Wilson interval; median iterations and median path ratio "
                     "over the converged runs.\n")
        header = "| law | " + " | ".join(title for c, title in CONDITIONS if c in summaries) + " |"
        lines.append(header)
        lines.append("|---" * (1 + len(summaries)) + "|")
        laws = list(next(iter(summaries.values())).keys())
        for law in laws:
            cells = []
            for condition, _ in CONDITIONS:
                if condition not in summaries:
                    continue
                r = summaries[condition][law]
                cell = (f"{100 * float(r['success_rate']):.1f} [{100 * float(r['wilson_low']):.1f}, "
                        f"{100 * float(r['wilson_high']):.1f}]")
                if float(r["success_rate"]) > 0:
                    cell += f" · {float(r['median_iterations']):.0f} it · {float(r['median_path_ratio']):.3f}"
                cells.append(cell)
            lines.append(f"| `{law}` | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", required=True, help="folder of the study's CSV files")
    parser.add_argument("--out", required=True, help="folder for the PNG files")
    parser.add_argument("--markdown", help="also write the summary tables to this file")
    args = parser.parse_args()
    if not os.path.isdir(args.data):
        sys.exit(f"domain_figures.py: no such folder: {args.data}")
    os.makedirs(args.out, exist_ok=True)
    written = [p for p in (plot_sweep(s, args.data, args.out) for s in SWEEPS) if p]
    if not written:
        sys.exit(f"domain_figures.py: no domain_*.csv in {args.data}")
    for path in written:
        print(path)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(markdown(args.data))
        print(args.markdown)


if __name__ == "__main__":
    main()
