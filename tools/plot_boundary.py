#!/usr/bin/python3
"""Flutter boundary over Mach for `osprey flutter-boundary` (aero = cfd).

usage: plot_boundary.py BOUNDARY.csv [BOUNDARY.csv ...] OUT.png

Flutter points (onset: filled, stable again above: open) against Mach, with
the seed's inviscid Euler points of Isogai case A for comparison (SPEC §9, §11:
V_F* = 0.483 at M 0.825; at M 0.875 unstable from 0.447, stable again from
2.038, unstable from 2.59). Several files (a boundary run as several
invocations, one per group of Mach numbers) are drawn as one boundary; the
lowest onset point of each Mach number is joined by a line.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SEED = [(0.825, 0.483, "onset"), (0.875, 0.447, "onset"), (0.875, 2.038, "recovery"),
        (0.875, 2.59, "onset")]


def read_points(path):
    """(mach, vf, onset) rows of one boundary.csv ('#' lines are comments); a
    missing or empty file has none."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = [ln for ln in f if not ln.startswith("#")]
        d = np.atleast_1d(np.genfromtxt(lines, delimiter=",", names=True, dtype=None,
                                        encoding="utf-8"))
    except (OSError, ValueError):
        return []
    if not d.size or not d.dtype.names:
        return []
    # Flutter points only: boundary.csv also has the rows where the class of the
    # motion changes (kind equilibrium_change, class_change; issue 27), and a
    # ROM boundary flags the points of models that failed their validation
    # (column valid, rom.max_validation_error): those are left out.
    valid = d["valid"] if "valid" in d.dtype.names else np.ones(d.size, dtype=int)
    return [(float(m), float(v), k == "onset")
            for m, v, k, ok in zip(d["mach"], d["vf"], d["kind"], valid)
            if k in ("onset", "recovery") and int(ok) == 1]


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    rows = [r for path in argv[1:-1] for r in read_points(path)]
    fig, ax = plt.subplots(figsize=(7, 5))
    if rows:
        m, v, on = (np.array(c) for c in zip(*rows))
        ax.plot(m[on], v[on], "o", color="C0", label="osprey, onset")
        ax.plot(m[~on], v[~on], "o", mfc="none", color="C0", label="osprey, stable again")
        first = sorted({mm: min(v[on & (m == mm)]) for mm in set(m[on])}.items())
        if len(first) > 1:
            ax.plot(*zip(*first), "-", color="C0", alpha=0.5)
    for sm, sv, k in SEED:
        ax.plot(sm, sv, "s" if k == "onset" else "D", mfc="none" if k != "onset" else "C3",
                color="C3", label=None)
    ax.plot([], [], "s", color="C3", label="seed (Euler), onset")
    ax.plot([], [], "D", mfc="none", color="C3", label="seed, stable again")
    ax.set_xlabel("Mach")
    ax.set_ylabel("V_F")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(argv[-1], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
