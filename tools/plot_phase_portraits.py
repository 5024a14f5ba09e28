#!/usr/bin/python3
"""Phase portraits of every sample of `osprey flutter-boundary` (issue 27).

usage: plot_phase_portraits.py SUMMARY.json OUT_DIR

For each Mach number, from the response file of each sample that has one
(summary.json "samples": "response", relative to the summary's folder: runs/*/
response.csv of the CFD runs, responses/*.csv of the analytic model with
flutter.write_responses), in V_F order:
  OUT_DIR/phase_m<M>.png       alpha against h/b
  OUT_DIR/phase_rate_m<M>.png  alpha against d(alpha)/d(tau)
one panel per sample, titled with V_F and the class of the motion; the record
grows darker with time and ends at a dot, the sample's mean is a cross. Runs
superseded by a rerun at a finer step are left out.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {"stable": "C0", "lco": "C2", "unstable": "C3", "diverged": "k"}
NCOLS = 4


def read_response(path):
    d = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True, encoding="utf-8"))
    return d["tau"], d["h_over_b"], d["alpha_deg"]


def panels(samples, base, out, xkey):
    n = len(samples)
    nrows = max(1, math.ceil(n / NCOLS))
    fig, ax = plt.subplots(nrows, NCOLS, figsize=(3.2 * NCOLS, 2.8 * nrows), squeeze=False)
    for k in range(nrows * NCOLS):
        a = ax[k // NCOLS][k % NCOLS]
        if k >= n:
            a.axis("off")
            continue
        s = samples[k]
        tau, h, alpha = read_response(os.path.join(base, s["response"]))
        x = h if xkey == "h" else np.gradient(alpha, tau)
        colour = COLOURS.get(s["class"].partition("_about_")[0], "C7")
        # Early half faint, late half full: where the motion settles.
        mid = len(tau) // 2
        a.plot(x[: mid + 1], alpha[: mid + 1], "-", color=colour, lw=0.5, alpha=0.35)
        a.plot(x[mid:], alpha[mid:], "-", color=colour, lw=0.7)
        a.plot(x[-1:], alpha[-1:], "o", color=colour, ms=3)
        if xkey == "h" and s.get("mean_h_over_b") is not None and s.get("mean_alpha_deg") is not None:
            a.plot([s["mean_h_over_b"]], [s["mean_alpha_deg"]], "x", color="k", ms=6)
        a.set_title("V_F %.6g: %s" % (s["vf"], s["class"]), fontsize=8)
        a.tick_params(labelsize=6)
        a.set_xlabel("h/b" if xkey == "h" else "d alpha / d tau [deg]", fontsize=7)
        a.set_ylabel("alpha [deg]", fontsize=7)
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        summary = json.load(f)
    base = os.path.dirname(os.path.abspath(argv[1]))
    by_mach = {}
    for s in summary.get("samples", []):
        if s.get("response") and not s.get("superseded"):
            by_mach.setdefault(s["mach"], []).append(s)
    if not by_mach:
        print("plot_phase_portraits.py: no sample has a response file (set "
              "flutter.write_responses for the analytic model)", file=sys.stderr)
        return 0
    for mach, samples in sorted(by_mach.items()):
        samples.sort(key=lambda s: s["vf"])
        panels(samples, base, os.path.join(argv[2], "phase_m%.4f.png" % mach), "h")
        panels(samples, base, os.path.join(argv[2], "phase_rate_m%.4f.png" % mach), "rate")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
