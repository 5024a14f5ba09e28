#!/usr/bin/python3
"""Loops of a forced-motion run for `osprey run` (case.type = forced).

usage: plot_loops.py RESPONSE.csv OUTDIR

Writes OUTDIR/loops.png: C_l and C_m (about the pivot) against alpha, and
C_l, C_m against tau.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    d = np.genfromtxt(argv[1], delimiter=",", names=True)
    fig, ax = plt.subplots(2, 2, figsize=(10, 8))
    ax[0, 0].plot(d["alpha_deg"], d["cl"], lw=0.8)
    ax[0, 0].set_xlabel("alpha [deg]")
    ax[0, 0].set_ylabel("C_l")
    ax[0, 1].plot(d["alpha_deg"], d["cm"], lw=0.8)
    ax[0, 1].set_xlabel("alpha [deg]")
    ax[0, 1].set_ylabel("C_m (pivot)")
    ax[1, 0].plot(d["tau"], d["cl"], lw=0.8)
    ax[1, 0].set_xlabel("tau")
    ax[1, 0].set_ylabel("C_l")
    ax[1, 1].plot(d["tau"], d["cm"], lw=0.8)
    ax[1, 1].set_xlabel("tau")
    ax[1, 1].set_ylabel("C_m")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(argv[2], "loops.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
