#!/usr/bin/python3
"""Transition loops of an unsteady `osprey run` with free transition.

usage: plot_transition_loops.py RESPONSE.csv OUTDIR

Writes OUTDIR/transition_loops.png: x_tr of both surfaces against alpha (the
hysteresis loops) and against tau (response.csv columns xtr_upper, xtr_lower;
the first sample is the steady start).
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
    if "xtr_upper" not in d.dtype.names:
        print("plot_transition_loops.py: no x_tr columns in " + argv[1], file=sys.stderr)
        return 1
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for name, style in (("xtr_upper", "-"), ("xtr_lower", "--")):
        ax[0].plot(d["alpha_deg"], d[name], style, lw=0.9, label=name)
        ax[1].plot(d["tau"], d[name], style, lw=0.9, label=name)
    ax[0].set_xlabel("alpha [deg]")
    ax[0].set_ylabel("x_tr / c")
    ax[1].set_xlabel("tau")
    ax[1].set_ylabel("x_tr / c")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(argv[2], "transition_loops.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
