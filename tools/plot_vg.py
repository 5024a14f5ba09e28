#!/usr/bin/python3
"""V-g and root-locus plots of the section with reduced-order aerodynamics
(`osprey identify`, `osprey flutter-boundary` with flutter.aero = "rom").

usage: plot_vg.py MODES.csv VG.png ROOT_LOCUS.png

MODES.csv (mach,vf,branch,label,growth_rate,frequency_ratio,resolved): every
traced root of the coupled system against V_F. VG.png: growth rate and
frequency ratio of each branch against V_F (one column of panels per Mach
number, unresolved roots, outside the identified band, dotted). ROOT_LOCUS.png:
the roots in the complex plane, coloured by V_F.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    d = np.atleast_1d(np.genfromtxt(argv[1], delimiter=",", names=True, dtype=None,
                                    encoding="utf-8"))
    machs = sorted(set(float(m) for m in d["mach"]))
    fig, axes = plt.subplots(2, len(machs), figsize=(6 * len(machs), 7), squeeze=False,
                             sharex="col")
    for col, mach in enumerate(machs):
        dm = d[d["mach"] == mach]
        for b in sorted(set(int(x) for x in dm["branch"])):
            r = dm[dm["branch"] == b]
            if r.size < 2:
                continue
            label = str(r["label"][0])
            res = r["resolved"] == 1
            if not res.any():
                continue  # roots outside the identified band only: the model's extrapolation
            for ax, key in ((axes[0][col], "growth_rate"), (axes[1][col], "frequency_ratio")):
                line, = ax.plot(r["vf"][res], r[key][res], ".-", ms=2, lw=1,
                                label=label if key == "growth_rate" else None)
                ax.plot(r["vf"][~res], r[key][~res], ":", color=line.get_color(), lw=0.8)
        axes[0][col].axhline(0, color="k", lw=0.5)
        axes[0][col].set_ylabel("growth rate per tau")
        axes[1][col].set_ylabel("omega / omega_alpha")
        axes[1][col].set_xlabel("V_F")
        axes[0][col].set_title(f"M {mach:g}")
        g = dm["growth_rate"][dm["resolved"] == 1]
        if g.size:
            # The structural branches near zero matter; fast aerodynamic roots would flatten them.
            lo, hi = max(np.percentile(g, 2), -0.3), max(np.max(g), 0.05)
            axes[0][col].set_ylim(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo))
        f = dm["frequency_ratio"][dm["resolved"] == 1]
        if f.size:
            axes[1][col].set_ylim(0, 1.1 * np.max(f))
        axes[0][col].legend(fontsize=7)
        axes[0][col].grid(True, alpha=0.3)
        axes[1][col].grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)

    fig, ax = plt.subplots(figsize=(7, 5))
    res = d["resolved"] == 1
    sc = ax.scatter(d["growth_rate"][res], d["frequency_ratio"][res], c=d["vf"][res], s=3,
                    cmap="viridis")
    fig.colorbar(sc, label="V_F")
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("growth rate per tau")
    ax.set_ylabel("omega / omega_alpha")
    ax.set_title("root locus (resolved roots)")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(argv[3], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
