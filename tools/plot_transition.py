#!/usr/bin/python3
"""Free transition of a steady `osprey run` (transition.mode = "free").

usage: plot_transition.py SURFACE.csv SUMMARY.json TRANSITION.csv OUTDIR

Writes OUTDIR/transition.png: the IBL's amplification N over x/c on both
surfaces with N_crit, the RANS skin friction C_f (and the IBL's) with the
applied x_tr marked, and x_tr per update (transition.csv).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for k in rows[0] if rows else []:
        try:
            out[k] = [float(r[k]) for r in rows]
        except ValueError:
            out[k] = [r[k] for r in rows]
    return out


def main(argv):
    if len(argv) != 5:
        print(__doc__, file=sys.stderr)
        return 2
    s = read(argv[1])
    with open(argv[2]) as f:
        summ = json.load(f)
    t = read(argv[3])
    if "ibl_n" not in s:
        print("plot_transition.py: surface.csv has no IBL columns", file=sys.stderr)
        return 1
    ncrit = summ["transition"]["ncrit"]
    xtr = {1.0: summ["xtr_upper"], 0.0: summ["xtr_lower"]}
    fig, ax = plt.subplots(3, 1, figsize=(8, 11))
    for side, name, style in ((1.0, "upper", "-"), (0.0, "lower", "--")):
        pts = sorted(
            (xc, n, cf, icf)
            for xc, n, cf, icf, u in zip(s["x_c"], s["ibl_n"], s["cf"], s["ibl_cf"], s["ibl_upper"])
            if u == side
        )
        xc = [p[0] for p in pts]
        ax[0].plot(xc, [p[1] for p in pts], style, lw=1.2, label=name)
        line = ax[1].plot(xc, [p[2] for p in pts], style, lw=1.2, label=name + " RANS")[0]
        ax[1].plot(xc, [p[3] for p in pts], ":", color=line.get_color(), lw=1.0,
                   label=name + " IBL")
        for a in ax[:2]:
            a.axvline(xtr[side], color=line.get_color(), lw=0.8, ls=style, alpha=0.7)
    ax[0].axhline(ncrit, color="k", lw=0.8, ls=":", label="N_crit %g" % ncrit)
    ax[0].set_ylabel("N (IBL e^N)")
    ax[0].set_title("x_tr upper %.4f, lower %.4f (vertical lines)" % (xtr[1.0], xtr[0.0]))
    ax[1].set_ylabel("C_f (tau_w / q_inf)")
    for a in ax[:2]:
        a.set_xlabel("x/c")
        a.set_xlim(0, 1)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    if t and "cycle" in t:
        ok = [i for i, st in enumerate(t["status"]) if str(st).startswith("ok")]
        c = [t["cycle"][i] for i in ok]
        ax[2].plot(c, [t["xtr_upper"][i] for i in ok], "o-", ms=2, label="upper")
        ax[2].plot(c, [t["xtr_lower"][i] for i in ok], "s--", ms=2, label="lower")
        ax[2].set_xlabel("cycle")
        ax[2].set_ylabel("applied x_tr")
        ax[2].grid(alpha=0.3)
        ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(argv[4], "transition.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
