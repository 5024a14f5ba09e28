#!/usr/bin/env bash
# Strong scaling of `osprey run` on a 512 x 128 C-grid (NACA 0012, M 0.8,
# 4-level W-cycle multigrid, a fixed number of cycles): 1 rank x 1 thread,
# 2 ranks x 1 thread (domain decomposition) and 1 rank x 2 threads (OpenMP).
# Prints the time per cycle and the parallel efficiency t1 / (2 t2), and
# writes perf/results/strong_scaling.json (commit, device, timings).
# Usage: perf/strong_scaling.sh [cycles]   (OSPREY_BIN overrides the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${OSPREY_BIN:-build/src/driver/osprey}
cycles=${1:-20}
work=${TMPDIR:-/tmp}/osprey_strong_scaling_$$
mkdir -p perf/results "$work"
sets=(--set grid.cells_airfoil=384 --set grid.cells_wake=64 --set grid.cells_normal=128
      --set run.max_iterations=$cycles --set run.residual_drop=20 --set output.plots=false
      --set output.flow_file=false)
run() {  # name ranks threads
  OMP_NUM_THREADS=$3 OMP_PROC_BIND=false mpiexec --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1 \
    -n "$2" "$bin" run inputs/naca0012_euler_m080_a125.toml -q -o "$work/$1" "${sets[@]}" >"$work/$1.log" 2>&1
}
trap 'rm -rf "$work"' EXIT
run r1t1 1 1
run r2t1 2 1
run r1t2 1 2
/usr/bin/python3 - "$work" "$cycles" "$(git rev-parse --short=12 HEAD)" <<'PY'
import csv, json, platform, sys
work, cycles, commit = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def per_cycle(name):
    rows = list(csv.DictReader(open(f"{work}/{name}/history.csv")))
    # Loop time only (set-up excluded): from the end of cycle 1 to the last cycle.
    return (float(rows[-1]["wall_s"]) - float(rows[0]["wall_s"])) / (len(rows) - 1)
t = {n: per_cycle(n) for n in ("r1t1", "r2t1", "r1t2")}
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
s = json.load(open(f"{work}/r2t1/summary.json"))
out = {"commit": commit, "device": cpu, "grid": "512x128", "cells": s["cells"], "cycles": cycles,
       "multigrid_levels": s["multigrid_levels"],
       "seconds_per_cycle": {"1 rank x 1 thread": t["r1t1"], "2 ranks x 1 thread": t["r2t1"],
                             "1 rank x 2 threads": t["r1t2"]},
       "efficiency_2_ranks": t["r1t1"] / (2 * t["r2t1"]),
       "efficiency_2_threads": t["r1t1"] / (2 * t["r1t2"])}
json.dump(out, open("perf/results/strong_scaling.json", "w"), indent=2)
print(f"512x128, {cycles} cycles, {cpu}")
for k, v in out["seconds_per_cycle"].items(): print(f"  {k:20s} {v*1e3:8.1f} ms/cycle")
print(f"  parallel efficiency: 2 ranks {100*out['efficiency_2_ranks']:.0f}%, 2 threads {100*out['efficiency_2_threads']:.0f}%")
PY
rm -rf "$work"
