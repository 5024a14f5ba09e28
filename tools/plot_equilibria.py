#!/usr/bin/python3
"""Mean h/b and mean alpha against V_F, the class of the motion marked, for
`osprey flutter-boundary` (issue 27: multiple equilibrium points).

usage: plot_equilibria.py SWEEP.csv OUT.png

One column per Mach number: the means over the last cycles of each sample's
response (sweep.csv mean_h_over_b, mean_alpha_deg), coloured by the class
(docs/structure.md, "Classes of the motion"); circles about the original
equilibrium, squares about a new one, crosses for diverged runs; a limit
cycle's amplitude is drawn as a bar about its mean. The axes span the samples
that settle (stable, limit cycle); the window mean of a growing motion beyond
them is drawn at the edge. Runs superseded by a rerun
at a finer step and undetermined samples are left out. The seed's sequence at
M 0.875, fully turbulent: a new equilibrium from V_F 1.4, a limit cycle about
it from 2.2, a single equilibrium again above 2.4.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {"stable": "C0", "lco": "C2", "unstable": "C3", "diverged": "k"}


def split_class(c):
    """'lco_about_new' -> ('lco', 'new'); 'diverged' -> ('diverged', '')."""
    kind, _, about = c.partition("_about_")
    return kind, about


def read_sweep(path):
    d = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True, dtype=None,
                                    encoding="utf-8"))
    if not d.size or not d.dtype.names or "class" not in d.dtype.names:
        return None
    keep = d["class"] != "undetermined"
    if "superseded" in d.dtype.names:
        keep &= d["superseded"] == 0
    return d[keep]


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    d = read_sweep(argv[1])
    if d is None:
        print("plot_equilibria.py: %s has no class column (written before issue 27)" % argv[1],
              file=sys.stderr)
        return 1
    if not np.isfinite(d["mean_h_over_b"]).any():
        # Eigenvalue samples have no response and so no means.
        print("plot_equilibria.py: no sample of %s has a response (eigenvalues): no plot" % argv[1],
              file=sys.stderr)
        return 0
    machs = np.unique(d["mach"])
    fig, ax = plt.subplots(2, len(machs), figsize=(4.5 * len(machs), 6.5), sharex="col",
                           squeeze=False)
    for i, mach in enumerate(machs):
        s = d[d["mach"] == mach]
        s = s[np.argsort(s["vf"])]
        for row, (key, amp, label) in enumerate((("mean_h_over_b", "lco_h_over_b", "mean h/b"),
                                                 ("mean_alpha_deg", "lco_alpha_deg",
                                                  "mean alpha [deg]"))):
            a = ax[row][i]
            # The axis spans the samples that settle (stable, limit cycle): the
            # window mean of a growing motion is no equilibrium and may be huge
            # (a linear response grown by e^100); those are drawn at the edge.
            kinds = np.array([split_class(str(c))[0] for c in s["class"]])
            settled = (kinds == "stable") | (kinds == "lco")
            ends = np.concatenate([s[key][settled] - np.nan_to_num(np.abs(s[amp][settled])),
                                   s[key][settled] + np.nan_to_num(np.abs(s[amp][settled]))])
            ends = ends[np.isfinite(ends)]
            y = s[key].astype(float)
            if ends.size:
                lo, hi = ends.min(), ends.max()
                pad = max(0.1 * (hi - lo), 1e-6)
                lo, hi = lo - pad, hi + pad
                a.set_ylim(lo, hi)
                y = np.clip(y, lo, hi)
            a.plot(s["vf"], y, "-", color="0.7", lw=0.8)
            for cls in np.unique(s["class"]):
                kind, about = split_class(str(cls))
                sel = s["class"] == cls
                q = s[sel]
                marker = "x" if kind == "diverged" else ("s" if about == "new" else "o")
                colour = COLOURS.get(kind, "C7")
                a.plot(q["vf"], y[sel], marker, color=colour, ms=5,
                       mfc="none" if kind == "unstable" else colour, label=str(cls))
                if kind == "lco":
                    a.errorbar(q["vf"], q[key], yerr=np.abs(q[amp]), fmt="none", ecolor=colour,
                               lw=0.8, capsize=2)
            a.axhline(0.0, color="k", lw=0.5)
            a.set_ylabel(label)
            a.grid(True, alpha=0.3)
        ax[0][i].set_title("M = %g" % mach, fontsize=10)
        ax[0][i].legend(fontsize=7)
        ax[1][i].set_xlabel("speed index V_F")
    fig.suptitle("equilibria of the motion (bar: limit-cycle amplitude)", fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
