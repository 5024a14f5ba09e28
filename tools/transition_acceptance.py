#!/usr/bin/python3
"""Measured table of the free-transition cases of issue 22 (docs/transition.md §11.7).

usage: transition_acceptance.py OUTROOT

Reads OUTROOT/<run>/summary.json of the runs listed below (missing runs are
listed as such) and prints a markdown table: x_tr per surface against the
seed's RANS value and XFOIL 6.99 (where it applies), the difference to the
seed, pass/fail against the issue's tolerance (0.01 c for the NACA 0012 table
rows, 0.02 c otherwise), cycles, density-residual drop, the spread of the
applied x_tr over the last 10 updates, the run's convergence flag and the
fraction of the wall time the transition updates took.

Reference values: the seed's tables 5.2 / 5.3 (NACA 0012 RANS columns) and
6.1 (alpha 1, three grids) and its text for NLF(1)-0416, NACA 64A012 and
64A010 (issue 22); XFOIL 6.99: ../shared/testdata/xfoil/*.pol.
"""
import json
import os
import sys

# run folder, label, (seed upper, seed lower), (XFOIL upper, lower), tolerance
CASES = [
    ("sweep0012/case_000", "NACA 0012 α 0 N 9", (0.516, 0.516), (0.5156, 0.5156), 0.01),
    ("sweep0012/case_002", "NACA 0012 α 2 N 9", (0.328, 0.703), (0.3219, 0.7056), 0.01),
    ("sweep0012/case_004", "NACA 0012 α 4 N 9", (0.153, 0.865), (0.1450, 0.8733), 0.01),
    ("sweep0012/case_006", "NACA 0012 α 6 N 9", (0.034, 0.930), (0.0556, 0.9705), 0.01),
    ("a8_n9", "NACA 0012 α 8 N 9", (0.019, 0.965), (0.0272, 0.9960), 0.01),
    ("sweep0012/case_001", "NACA 0012 α 0 N 7", (0.454, 0.454), (0.4536, 0.4536), 0.01),
    ("sweep0012/case_003", "NACA 0012 α 2 N 7", (0.274, 0.63), (0.2703, 0.6340), 0.01),
    ("sweep0012/case_005", "NACA 0012 α 4 N 7", (0.122, 0.806), (0.1166, 0.8116), 0.01),
    ("sweep0012/case_007", "NACA 0012 α 6 N 7", (0.031, 0.920), (0.0473, 0.9414), 0.01),
    ("a8_n7", "NACA 0012 α 8 N 7", (0.015, 0.958), (0.0251, 0.9929), 0.01),
    ("a1_n7_g128", "NACA 0012 α 1 N 7, 128 × 32 (seed coarse)", (0.359, 0.537), (0.3619, 0.5437), 0.02),
    ("a1_n7_g256", "NACA 0012 α 1 N 7, 256 × 64 (seed medium)", (0.364, 0.542), (0.3619, 0.5437), 0.02),
    ("a1_n7_g512", "NACA 0012 α 1 N 7, 512 × 128 (seed fine)", (0.365, 0.541), (0.3619, 0.5437), 0.02),
    # XFOIL here: the seed's table 5.1 column (no XFOIL 6.99 data for it).
    ("nlf0416", "NLF(1)-0416 α 2.03 M 0.3 N 7", (0.368, 0.60), (0.37, 0.63), 0.02),
    # The seed gives the top surface only; a symmetric section at -alpha has
    # the top x_tr as its bottom one, so the bottom column is the seed's top
    # value at the opposite alpha (and at alpha 0 both are the same).
    ("n64a012_am2", "NACA 64A012 α −2 M 0.4", (0.495, 0.606), None, 0.02),
    ("n64a012_a0", "NACA 64A012 α 0 M 0.4", (0.549, 0.549), None, 0.02),
    ("n64a012_a2", "NACA 64A012 α 2 M 0.4", (0.606, 0.495), None, 0.02),
    ("n64a010_g312", "NACA 64A010 M 0.8 N 7, 312 × 72", (0.478, 0.478), None, 0.02),
    ("n64a010_g624", "NACA 64A010 M 0.8 N 7, 624 × 144", (0.496, 0.496), None, 0.02),
    ("n64a010_g1248", "NACA 64A010 M 0.8 N 7, 1248 × 288", (0.507, 0.507), None, 0.02),
]


def f(v, d=4):
    return "–" if v is None else ("%.*f" % (d, v))


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    print("| case | surface | seed | XFOIL | ours | ours − seed | pass | source | cycles | "
          "drop | spread (10 upd.) | converged | IBL share of wall |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for run, label, seed, xf, tol in CASES:
        p = os.path.join(argv[1], run, "summary.json")
        if not os.path.exists(p):
            print("| %s | – | %s | | not run | | | | | | | | |" % (label, " / ".join(f(s, 3) for s in seed)))
            continue
        j = json.load(open(p))
        t = j["transition"]
        for k, side in enumerate(("upper", "lower")):
            ours = j["xtr_" + side]
            d = None if seed[k] is None else ours - seed[k]
            ok = "–" if d is None else ("pass" if abs(d) <= tol else "**fail**")
            sp = t[side]["xtr_spread_last10"]
            print("| %s | %s | %s | %s | %s | %s | %s | %s | %d | %.2f | %s | %s | %.4f |" % (
                label if k == 0 else "", side, f(seed[k], 3), f(xf[k] if xf else None),
                f(ours), "–" if d is None else "%+.4f" % d, ok, t[side]["source"],
                j["iterations"], j["residual_drop"], "–" if sp is None else "%.1e" % sp,
                "yes" if j["converged"] else "no", t["update_fraction"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
