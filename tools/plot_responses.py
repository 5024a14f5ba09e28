#!/usr/bin/python3
"""h/b and alpha against tau of several coupled runs, one row each.

usage: plot_responses.py OUT.png RUN_DIR [RUN_DIR ...]

Each RUN_DIR holds a response.csv (tau, h_over_b, alpha_deg, ...), as the run
folders of `osprey flutter-boundary` (runs/m*_vf*) and `osprey run` do; the
row is labelled with the folder's name.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, dirs = sys.argv[1], sys.argv[2:]
    fig, axes = plt.subplots(len(dirs), 1, figsize=(9, 1.9 * len(dirs)), sharex=True, squeeze=False)
    for ax, d in zip(axes[:, 0], dirs):
        with open(os.path.join(d, "response.csv")) as f:
            rows = list(csv.DictReader(f))
        tau = [float(r["tau"]) for r in rows]
        ax.plot(tau, [float(r["h_over_b"]) for r in rows], lw=0.8, label="h/b")
        ax.set_ylabel("h/b")
        a2 = ax.twinx()
        a2.plot(tau, [float(r["alpha_deg"]) for r in rows], lw=0.8, color="C1", label="alpha")
        a2.set_ylabel("alpha [deg]")
        ax.set_title(os.path.basename(os.path.normpath(d)), fontsize=8, loc="left")
    axes[-1, 0].set_xlabel("tau")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
