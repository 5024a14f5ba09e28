#!/usr/bin/env bash
# Roofline of the Runge-Kutta stage kernels. For 1 and 2 OpenMP threads, one
# process each measures the machine's ceilings (STREAM triad bandwidth, FMA
# peak: bench_kernels --peaks) and then times the kernels of one stage on the
# 512 x 128 box, with their compulsory bytes and flops counted as written
# (perf/README.md). Writes perf/results/roofline.json (commit, device,
# threads, every number) and perf/results/roofline.png (each kernel and the
# whole stage under the two ceilings of each thread count).
#
# usage: perf/roofline.sh [bench_kernels arguments, e.g. --steps 40]
# BENCH_BIN overrides the benchmark binary (default build/perf/bench_kernels).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BENCH_BIN:-build/perf/bench_kernels}
out=perf/results
mkdir -p "$out"
[[ -x $bin ]] || { echo "roofline.sh: $bin not built (cmake --build build --target bench_kernels)" >&2; exit 2; }
load=$(cut -d' ' -f1-3 /proc/loadavg)
commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
[[ -z $(git status --porcelain --untracked-files=no 2>/dev/null) ]] || commit="$commit (modified)"
for t in 1 2; do
  OMP_NUM_THREADS=$t OMP_PROC_BIND=spread OMP_PLACES=threads "$bin" --peaks "$@" \
    --json "$out/roofline_${t}t.json" >/dev/null
done
/usr/bin/python3 - "$out" "$load" "$(cut -d' ' -f1-3 /proc/loadavg)" "$commit" <<'PY'
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out, load_before, load_after, commit = sys.argv[1:5]
runs = {t: json.load(open(f"{out}/roofline_{t}t.json")) for t in (1, 2)}
# The checkout's commit (the binary's own, baked in at configure time, may be older).
summary = {"benchmark": "roofline", "commit": commit, "binary_commit": runs[1]["commit"],
           "device": runs[1]["device"],
           "grid": runs[1]["grid"], "load_average_before": load_before,
           "load_average_after": load_after, "runs": {}}
fig, ax = plt.subplots(figsize=(8, 5.5))
colors = {1: "tab:blue", 2: "tab:red"}
markers = {"boundary_conditions": "v", "cell_aux": "s", "fused_residual_dissipative": "D",
           "fused_residual_convective": "d", "residual_smoothing": "^", "rk_update": "o"}
ai = np.logspace(-2.5, 1.5, 200)
for t, d in runs.items():
    pk = d["peaks"]
    bw, peak = pk["stream_triad_gbytes_per_second"], pk["fma_peak_gflops_per_second"]
    stage_bw = d["achieved_gbytes_per_second"]
    summary["runs"][f"{t}_threads"] = {
        "threads": d["threads"],
        "stream_triad_gbytes_per_second": bw,
        "fma_peak_gflops_per_second": peak,
        "cell_stage_updates_per_second": d["cell_stage_updates_per_second"],
        "bytes_per_cell_stage": d["bytes_per_cell_stage"],
        "flops_per_cell_stage": d["flops_per_cell_stage"],
        "stage_gbytes_per_second": stage_bw,
        "stage_fraction_of_triad": stage_bw / bw,
        "stage_gflops_per_second": d["achieved_gflops_per_second"],
        "kernels": d["kernels"],
    }
    c = colors[t]
    ax.loglog(ai, np.minimum(peak, bw * ai), color=c, lw=1.2,
              label=f"{t} thread{'s' if t > 1 else ''}: triad {bw:.1f} GB/s, FMA {peak:.0f} GFLOP/s")
    for name, k in d["kernels"].items():
        if k["flops_per_cell"] <= 0:
            continue
        x = k["flops_per_cell"] / k["bytes_per_cell"]
        ax.plot(x, k["gflops_per_second"], markers[name], color=c, mfc="none", ms=7)
    x = d["flops_per_cell_stage"] / d["bytes_per_cell_stage"]
    ax.plot(x, d["achieved_gflops_per_second"], "*", color=c, ms=14,
            label=f"whole stage, {t}t: {d['cell_stage_updates_per_second']/1e6:.1f} M/s, "
                  f"{stage_bw:.1f} GB/s ({100*stage_bw/bw:.0f} % of triad)")
for name, m in markers.items():
    if name != "boundary_conditions":
        ax.plot([], [], m, color="gray", mfc="none", label=name)
ax.set_xlabel("arithmetic intensity [flop / byte] (compulsory bytes as written)")
ax.set_ylabel("GFLOP/s")
ax.set_title(f"RK stage kernels, {runs[1]['grid']}, commit {commit[:10]}, load {load_before}")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=7, loc="lower right")
fig.tight_layout()
fig.savefig(f"{out}/roofline.png", dpi=120)
json.dump(summary, open(f"{out}/roofline.json", "w"), indent=2)
for t in (1, 2):
    r = summary["runs"][f"{t}_threads"]
    print(f"{t} thread(s): {r['cell_stage_updates_per_second']/1e6:.2f} M cell-stage updates/s, "
          f"{r['bytes_per_cell_stage']:.0f} B and {r['flops_per_cell_stage']:.0f} flop per cell-stage, "
          f"{r['stage_gbytes_per_second']:.2f} GB/s = {100*r['stage_fraction_of_triad']:.0f} % of the "
          f"triad {r['stream_triad_gbytes_per_second']:.1f} GB/s; FMA peak "
          f"{r['fma_peak_gflops_per_second']:.0f} GFLOP/s")
print(f"load average before/after: {load_before} / {load_after}; {out}/roofline.json, {out}/roofline.png")
PY
