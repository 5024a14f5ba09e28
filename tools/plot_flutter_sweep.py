#!/usr/bin/python3
"""Growth rate and frequency against V_F for `osprey flutter-boundary`.

usage: plot_flutter_sweep.py SWEEP.csv FLUTTER_POINTS.csv OUT.png

One curve per Mach number; sweep points and refinement evaluations are marked
differently, flutter points are drawn as vertical lines (solid: onset, dashed:
stable again above). A run superseded by its rerun at a finer step (the sweep.csv
column `superseded`) is drawn as an open square beside its rerun.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    sweep_file, points_file, out = argv[1:]
    s = np.atleast_1d(np.genfromtxt(sweep_file, delimiter=",", names=True, dtype=None, encoding="utf-8"))
    p = None
    if os.path.exists(points_file):
        p = np.atleast_1d(np.genfromtxt(points_file, delimiter=",", names=True, dtype=None, encoding="utf-8"))
        if p.size == 0 or p.dtype.names is None:
            p = None
    fig, ax = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for i, mach in enumerate(np.unique(s["mach"])):
        color = "C%d" % i
        valid = (s["mach"] == mach) & (s["valid"] > 0)
        old = s["superseded"] > 0 if "superseded" in s.dtype.names else np.zeros(s.shape, bool)
        sel = valid & ~old
        ax[0].plot(s["vf"][valid & old], s["growth_rate"][valid & old], "s", mfc="none", color=color, ms=5)
        order = np.argsort(s["vf"][sel])
        vf, g, w, ref = (s[k][sel][order] for k in ("vf", "growth_rate", "frequency_ratio", "refinement"))
        label = "M = %g" % mach
        ax[0].plot(vf, g, "-", color=color, lw=0.8, label=label)
        ax[0].plot(vf[ref == 0], g[ref == 0], "o", color=color, ms=4)
        ax[0].plot(vf[ref > 0], g[ref > 0], ".", color=color, ms=3)
        ax[1].plot(vf, w, "o-", color=color, lw=0.8, ms=3, label=label)
        if p is not None:
            for q in p[p["mach"] == mach]:
                ls = "-" if q["kind"] == "onset" else "--"
                for a in ax:
                    a.axvline(q["vf"], color=color, ls=ls, lw=0.7)
                ax[0].annotate("V_F* = %.4f" % q["vf"], (q["vf"], 0.0), fontsize=7, rotation=90,
                               xytext=(3, 5), textcoords="offset points")
    ax[0].axhline(0.0, color="k", lw=0.6)
    ax[0].set_ylabel("growth rate a [1/tau]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("flutter sweep (o: sweep, .: refinement)", fontsize=9)
    ax[1].set_ylabel("omega / omega_alpha")
    ax[1].set_xlabel("speed index V_F")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
