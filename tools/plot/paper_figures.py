#!/usr/bin/env python3
"""The paper's figures from esm-experiment's CSVs (python3-matplotlib and numpy only).

  --data DIR: toy.csv and toy_grid.csv (esm-experiment toy --all --csv --grid), and sweep/ (esm-experiment
              sweep --out): cost_grid.csv, summary.csv, runs/LAW-rzDEG.csv.
  --out DIR:  fig1_toy.png, and fig2_jp-desired.png ... fig5_pmj.png (one per law of the sweep).
"""
import argparse
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PAPER_FIGURES = {"jp-desired": 2, "jp-current": 3, "mjp": 4, "pmj": 5}
TITLES = {
    "jp-desired": "constant JPC (advance)",
    "jp-current": "varying JPC (retreat)",
    "mjp": "MJPC",
    "pmj": "PMJC",
}


def read_rows(path):
    if not os.path.exists(path):
        sys.exit(f"paper_figures.py: missing {path}; run esm-experiment first (see tools/esm figures)")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def grid(rows, x, y):
    xs = np.unique([float(r[x]) for r in rows])
    ys = np.unique([float(r[y]) for r in rows])
    z = np.full((len(ys), len(xs)), np.nan)
    xi = {v: i for i, v in enumerate(xs)}
    yi = {v: i for i, v in enumerate(ys)}
    for r in rows:
        z[yi[float(r[y])], xi[float(r[x])]] = float(r["cost"])
    return xs, ys, z


def isolines(ax, xs, ys, cost):
    positive = cost[np.isfinite(cost) & (cost > 0)]
    levels = np.geomspace(max(positive.min(), 1e-6), positive.max(), 18)
    ax.contour(xs, ys, np.where(np.isfinite(cost), cost, positive.max()), levels=levels, colors="0.6",
               linewidths=0.6)


def figure_1(data, out):
    rows = read_rows(os.path.join(data, "toy.csv"))
    xs, ys, cost = grid(read_rows(os.path.join(data, "toy_grid.csv")), "x", "y")
    paths = defaultdict(lambda: defaultdict(list))
    for r in rows:
        paths[r["law"]][r["start"]].append((float(r["x"]), float(r["y"])))
    laws = list(paths)
    cols = 4
    rows_n = math.ceil(len(laws) / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(3.0 * cols, 3.0 * rows_n), squeeze=False)
    for ax, law in zip(axes.flat, laws):
        isolines(ax, xs, ys, cost)
        total = 0.0
        for start, p in paths[law].items():
            p = np.array(p)
            total += np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))
            ax.plot(p[:, 0], p[:, 1], "-", color="tab:red", linewidth=1.2)
            ax.plot(p[0, 0], p[0, 1], "o", color="tab:red", markersize=3)
        ax.plot(0.1, 0.2, "k+", markersize=8)
        ax.set_xlim(xs[0], xs[-1])
        ax.set_ylim(ys[0], ys[-1])
        ax.set_aspect("equal")
        ax.set_title(f"{law} (paths {total:.1f})", fontsize=9)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(laws):]:
        ax.axis("off")
    fig.suptitle("Fig. 1: the toy problem of Sec. V, cost isolines and the paths from (±1.5, ±1.5) to (0.1, 0.2)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig1_toy.png"), dpi=80)
    plt.close(fig)


def read_run(path):
    rows = read_rows(path)
    t = np.array([float(r["t"]) for r in rows])
    pose = np.array([[float(r[k]) for k in ("tx", "ty", "tz", "rx", "ry", "rz")] for r in rows])
    # The rotation vector jumps from +pi to -pi when a run turns through pi: follow the angle instead,
    # then end it at the desired pose (rz = 0), so a run from pi that turns positively starts at -pi.
    rz = np.unwrap(pose[:, 5])
    pose[:, 5] = rz - 2 * np.pi * np.round(rz[-1] / (2 * np.pi))
    return t, pose


def sweep_figure(sweep, law, number, summary, out):
    tz, rz, cost = grid(read_rows(os.path.join(sweep, "cost_grid.csv")), "tz", "rz")
    fig, (ax_path, ax_t, ax_r) = plt.subplots(1, 3, figsize=(13, 4))
    isolines(ax_path, tz, rz, cost)
    runs = sorted(r for r in os.listdir(os.path.join(sweep, "runs")) if r.startswith(law + "-rz"))
    for name in runs:
        degrees = int(name[len(law) + 3:-4])
        if degrees == 45:
            continue
        _, pose = read_run(os.path.join(sweep, "runs", name))
        ax_path.plot(pose[:, 2], pose[:, 5], "-", color="tab:red", linewidth=1.2)
        ax_path.plot(pose[0, 2], pose[0, 5], "o", color="tab:red", markersize=3)
        outcome = summary.get((law, degrees), "")
        if outcome:
            ax_path.annotate(outcome, (pose[-1, 2], pose[-1, 5]), fontsize=7, color="tab:red")
    ax_path.axvline(0.0, color="k", linewidth=0.5, linestyle=":")
    ax_path.set_xlim(tz[0], tz[-1])
    ax_path.set_ylim(rz[0], rz[-1])
    ax_path.set_xlabel("tz (m)")
    ax_path.set_ylabel("rz (rad)")
    ax_path.set_title("(a) paths from rz = pi/6 ... pi, tz = 0", fontsize=9)

    t, pose = read_run(os.path.join(sweep, "runs", f"{law}-rz045.csv"))
    for i, name in enumerate(("tx", "ty", "tz")):
        ax_t.plot(t, pose[:, i], label=name)
    for i, name in enumerate(("rx", "ry", "rz")):
        ax_r.plot(t, pose[:, 3 + i], label=name)
    ax_t.set_title("(c) translation error, rz0 = pi/4", fontsize=9)
    ax_r.set_title("(d) rotation error, rz0 = pi/4", fontsize=9)
    ax_t.set_ylabel("m")
    ax_r.set_ylabel("rad")
    # At least +-1 cm: a law that does not translate shows a flat line, not magnified rounding noise.
    low, high = ax_t.get_ylim()
    ax_t.set_ylim(min(low, -0.01), max(high, 0.01))
    for ax in (ax_t, ax_r):
        ax.set_xlabel("t (s)")
        ax.axhline(0.0, color="k", linewidth=0.5)
        ax.legend(fontsize=8)
    fig.suptitle(f"Fig. {number}: {TITLES.get(law, law)} ({law})", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig{number}_{law}.png"), dpi=80)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", required=True, help="the folder esm-experiment wrote into")
    parser.add_argument("--out", required=True, help="where to write the PNGs")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    figure_1(args.data, args.out)

    sweep = os.path.join(args.data, "sweep")
    summary = {}
    laws = []
    for r in read_rows(os.path.join(sweep, "summary.csv")):
        degrees = round(math.degrees(float(r["rz"])))
        summary[(r["law"], degrees)] = r["failure"]
        if r["law"] not in laws:
            laws.append(r["law"])
    extra = 6
    for law in laws:
        number = PAPER_FIGURES.get(law)
        if number is None:
            number, extra = extra, extra + 1
        sweep_figure(sweep, law, number, summary, args.out)


if __name__ == "__main__":
    main()
