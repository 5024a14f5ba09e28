#!/usr/bin/python3
"""The identified model against its records (`osprey identify`).

usage: plot_rom_fit.py IDENTIFICATION.csv VALIDATION.csv OUT.png

Each CSV (s,h_over_b,alpha_deg,dcl,dcm,dcl_model,dcm_model): the input and the
CFD loads with the model's outputs from the same input, against the reduced
time s = U t / b. One column per record: inputs, C_l, C_m.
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
    fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex="col", squeeze=False)
    for col, (path, title) in enumerate(((argv[1], "identification"), (argv[2], "validation"))):
        d = np.genfromtxt(path, delimiter=",", names=True)
        a = axes[0][col]
        a.plot(d["s"], d["h_over_b"], label="h/b")
        a2 = a.twinx()
        a2.plot(d["s"], d["alpha_deg"], color="C1", label="alpha [deg]")
        a.set_ylabel("h/b")
        a2.set_ylabel("alpha [deg]", color="C1")
        a.set_title(title)
        for row, key in ((1, "dcl"), (2, "dcm")):
            ax = axes[row][col]
            ax.plot(d["s"], d[key], "k-", lw=1.2, label="CFD")
            ax.plot(d["s"], d[key + "_model"], "C3--", lw=1, label="model")
            err = np.linalg.norm(d[key] - d[key + "_model"]) / max(np.linalg.norm(d[key]), 1e-300)
            ax.set_ylabel("C_l - C_l0" if key == "dcl" else "C_m - C_m0")
            ax.text(0.01, 0.9, f"relative error {err:.2e}", transform=ax.transAxes, fontsize=8)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7, loc="lower right")
        axes[2][col].set_xlabel("s = U t / b")
    fig.tight_layout()
    fig.savefig(argv[3], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
