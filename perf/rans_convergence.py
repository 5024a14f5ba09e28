#!/usr/bin/env python3
"""Convergence milestones of a steady run from its history.csv (history_interval 1).

Usage: rans_convergence.py [--ref CL CD] OUT_DIR [OUT_DIR ...]

Prints, per run, the cycle and wall time at which the density residual first
fell 4, 5 and 6 orders (column `drop`), and the first cycle from which C_l
stays within 0.1 % and C_d within 1 % of their values at the end of the run
(force convergence; the run must be converged further than that, e.g. 6+
orders, for the end values to serve as the converged ones).
--ref CL CD: measure force convergence against these values instead (e.g.
those of a run converged much further).
"""
import csv
import sys


def milestones(path, ref=None):
    rows = list(csv.DictReader(open(path)))
    it = [int(r["iteration"]) for r in rows]
    wall = [float(r["wall_s"]) for r in rows]
    drop = [float(r["drop"]) for r in rows]
    cl = [float(r["cl"]) for r in rows]
    cd = [float(r["cd"]) for r in rows]
    out = {}
    for k in (4, 5, 6):
        hit = next((n for n, d in enumerate(drop) if d >= k), None)
        out[k] = (it[hit], wall[hit]) if hit is not None else None
    clf, cdf = ref if ref else (cl[-1], cd[-1])
    ok = [abs(a - clf) <= 1e-3 * abs(clf) and abs(b - cdf) <= 1e-2 * abs(cdf) for a, b in zip(cl, cd)]
    first = None
    for n in range(len(ok) - 1, -1, -1):
        if not ok[n]:
            break
        first = n
    out["force"] = (it[first], wall[first]) if first is not None else None
    out["end"] = (it[-1], wall[-1], drop[-1], cl[-1], cd[-1])
    return out


args = sys.argv[1:]
ref = None
if args and args[0] == "--ref":
    ref = (float(args[1]), float(args[2]))
    args = args[3:]
for d in args:
    m = milestones(d.rstrip("/") + "/history.csv", ref)
    f = lambda x: "never" if x is None else "%d cyc %.1f s" % x
    e = m["end"]
    print("%s: 4: %s | 5: %s | 6: %s | force: %s | end %d cyc %.1f s %.2f orders C_l %.5f C_d %.6f"
          % (d, f(m[4]), f(m[5]), f(m[6]), f(m["force"]), *e))
