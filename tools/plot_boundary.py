#!/usr/bin/python3
"""Flutter boundary over Mach for `osprey flutter-boundary` (aero = cfd).

usage: plot_boundary.py BOUNDARY.csv OUT.png

Flutter points (onset: filled, stable again above: open) against Mach, with
the seed's inviscid Euler points of Isogai case A for comparison (SPEC §9, §11:
V_F* = 0.483 at M 0.825; at M 0.875 unstable from 0.447, stable again from
2.038, unstable from 2.59).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SEED = [(0.825, 0.483, "onset"), (0.875, 0.447, "onset"), (0.875, 2.038, "recovery"),
        (0.875, 2.59, "onset")]


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    fig, ax = plt.subplots(figsize=(7, 5))
    try:
        d = np.atleast_1d(np.genfromtxt(argv[1], delimiter=",", names=True, dtype=None,
                                        encoding="utf-8"))
        if d.size and d.dtype.names:
            on = d["kind"] == "onset"
            ax.plot(d["mach"][on], d["vf"][on], "o", color="C0", label="osprey, onset")
            ax.plot(d["mach"][~on], d["vf"][~on], "o", mfc="none", color="C0",
                    label="osprey, stable again")
    except (OSError, ValueError):
        pass
    for m, v, k in SEED:
        ax.plot(m, v, "s" if k == "onset" else "D", mfc="none" if k != "onset" else "C3",
                color="C3", label=None)
    ax.plot([], [], "s", color="C3", label="seed (Euler), onset")
    ax.plot([], [], "D", mfc="none", color="C3", label="seed, stable again")
    ax.set_xlabel("Mach")
    ax.set_ylabel("V_F")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
