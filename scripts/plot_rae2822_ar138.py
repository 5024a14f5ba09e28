#!/usr/bin/python3
"""Plot an RAE 2822 run against the AGARD AR-138 measurements.

Usage: scripts/plot_rae2822_ar138.py RUN_DIR [--case 9] [--data DIR] [-o OUT.png]

A case without decoded data files (case 10) is drawn without measured points.

RUN_DIR is the output folder of `osprey run inputs/rae2822_case9_sa.toml`
(its surface.csv: x, y, cp, cf, cf_edge, dstar, theta per wall face). DIR holds the
decoded AR-138 files (default ../shared/data/experiments/rae2822_agard_ar138
beside the project): RAE2822_AR138_caseNN_cp.dat (upper and lower C_p) and
RAE2822_AR138_caseNN_bl_integrals.dat (C_f, delta*/c, theta/c per station).
Writes a 2 x 2 figure: C_p, C_f, delta*/c and theta/c over x/c. AR-138's
skin friction is referenced to the local dynamic pressure at the edge of the
boundary layer (as the seed notes for its figure 2.9), so the solid C_f lines
are cf_edge; the free-stream-referenced cf is drawn dashed.
Uses Debian's python3 (numpy, matplotlib).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_run(run_dir):
    path = os.path.join(run_dir, "surface.csv")
    try:
        rows = list(csv.DictReader(open(path)))
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    need = ("x", "y", "cp", "cf", "cf_edge", "dstar", "theta")
    missing = [k for k in need if rows and k not in rows[0]]
    if not rows or missing:
        sys.exit(f"{path}: no wall faces or missing columns {missing} (a viscous run is needed)")
    d = {k: np.array([float(r[k]) for r in rows]) for k in need}
    # Upper and lower surfaces: split at the leading edge (smallest x) along
    # the wall order, so a cambered section with y < 0 near the LE still
    # sorts correctly.
    ile = int(np.argmin(d["x"]))
    side = np.where(np.arange(len(d["x"])) >= ile, 1, 0)
    if np.mean(d["y"][side == 1]) < np.mean(d["y"][side == 0]):
        side = 1 - side
    return d, side


def load_table(path, usecols, dtype=float):
    try:
        return np.genfromtxt(path, comments="#", usecols=usecols, dtype=dtype)
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    default_data = os.path.join(here, "..", "..", "shared", "data", "experiments",
                                "rae2822_agard_ar138")
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--case", type=int, default=9)
    ap.add_argument("--data", default=default_data)
    ap.add_argument("-o", "--output", default=None)
    a = ap.parse_args()
    out = a.output or os.path.join(a.run_dir, f"rae2822_case{a.case}_ar138.png")
    d, side = load_run(a.run_dir)
    cp_file = os.path.join(a.data, f"RAE2822_AR138_case{a.case:02d}_cp.dat")
    bl_file = os.path.join(a.data, f"RAE2822_AR138_case{a.case:02d}_bl_integrals.dat")
    have_data = os.path.exists(cp_file) and os.path.exists(bl_file)
    if have_data:
        cp = load_table(cp_file, (0, 2, 3, 5))
        bl_x = load_table(bl_file, (0, 3, 4, 5))
        bl_side = load_table(bl_file, (2,), dtype=str)
    else:
        print(f"no AR-138 data for case {a.case} in {a.data}: Osprey only")

    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    labels = {1: "upper", 0: "lower"}
    colours = {1: "tab:blue", 0: "tab:red"}
    for s in (1, 0):
        m = side == s
        o = np.argsort(d["x"][m])
        x = d["x"][m][o]
        ax[0, 0].plot(x, d["cp"][m][o], color=colours[s], label=f"Osprey {labels[s]}")
        ax[0, 1].plot(x, d["cf_edge"][m][o], color=colours[s], label=f"Osprey {labels[s]} (q_e)")
        ax[0, 1].plot(x, d["cf"][m][o], "--", lw=0.8, color=colours[s],
                      label=f"Osprey {labels[s]} (q_inf)")
        ax[1, 0].plot(x, d["dstar"][m][o], color=colours[s], label=f"Osprey {labels[s]}")
        ax[1, 1].plot(x, d["theta"][m][o], color=colours[s], label=f"Osprey {labels[s]}")
    if have_data:
        ax[0, 0].plot(cp[:, 0], cp[:, 1], "o", mfc="none", color="tab:blue", label="AR-138 upper")
        ax[0, 0].plot(cp[:, 2], cp[:, 3], "s", mfc="none", color="tab:red", label="AR-138 lower")
        for s, mk in (("upper", "o"), ("lower", "s")):
            m = bl_side == s
            c = "tab:blue" if s == "upper" else "tab:red"
            for k, axk in ((1, ax[0, 1]), (2, ax[1, 0]), (3, ax[1, 1])):
                axk.plot(bl_x[m, 0], bl_x[m, k], mk, mfc="none", color=c, label=f"AR-138 {s}")
    ax[0, 0].invert_yaxis()
    for axk, name in ((ax[0, 0], "C_p"), (ax[0, 1], "C_f (on the edge dynamic pressure)"), (ax[1, 0], "delta*/c"),
                      (ax[1, 1], "theta/c")):
        axk.set_xlabel("x/c")
        axk.set_ylabel(name)
        axk.grid(alpha=0.3)
        axk.legend(fontsize=8)
    # Case 9's ranges; a separated case (10) needs room for its thick layer.
    big = d["dstar"][d["x"] < 0.98].max() > 0.015
    ax[1, 0].set_ylim(0, 0.03 if big else 0.015)
    ax[1, 1].set_ylim(0, 0.012 if big else 0.008)
    ax[0, 1].set_ylim(-0.002, 0.008)
    ax[0, 1].axhline(0.0, color="k", lw=0.6)
    run = os.path.basename(os.path.abspath(a.run_dir))
    fig.suptitle(f"RAE 2822 case {a.case}: Osprey ({run})" +
                 (" against AGARD AR-138" if have_data else " (no measured data decoded)"))
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)
    print(out)


if __name__ == "__main__":
    main()
