#!/usr/bin/env bash
# Strong scaling of a RANS-SA `osprey run` on the seed's 624 x 144 C-grid
# (RAE 2822 case 9 set-up: M 0.73, Re 6.5e6, forced transition, 4-level W
# cycle, a fixed number of cycles): 1 rank x 1 thread against 2 ranks x 1
# thread (domain decomposition: viscous stencil, nu~ ghosts and the SA lines
# through the cuts, docs/parallel.md). Repeats each `repeats` times in turn
# (1, 2, 1, 2, ...), prints the loop time per cycle of every run, the median
# efficiency t1 / (2 t2) and its spread, the load average, and writes
# perf/results/rans_scaling.json.
# Usage: perf/rans_scaling.sh [cycles] [repeats]   (OSPREY_BIN overrides the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${OSPREY_BIN:-build/src/driver/osprey}
cycles=${1:-10}
repeats=${2:-3}
work=${TMPDIR:-/tmp}/osprey_rans_scaling_$$
mkdir -p perf/results "$work"
sets=(--set grid.cells_airfoil=512 --set grid.cells_wake=56 --set grid.cells_normal=144
      --set run.max_iterations=$cycles --set run.residual_drop=20 --set output.plots=false
      --set output.flow_file=false)
run() {  # name ranks
  OMP_NUM_THREADS=1 OMP_PROC_BIND=false mpiexec --allow-run-as-root --oversubscribe --bind-to none \
    --mca mpi_yield_when_idle 1 -n "$2" "$bin" run inputs/rae2822_case9_sa.toml -q -o "$work/$1" \
    "${sets[@]}" >"$work/$1.log" 2>&1
}
trap 'rm -rf "$work"' EXIT
load0=$(cut -d' ' -f1 /proc/loadavg)
for k in $(seq 1 "$repeats"); do
  run r1_$k 1
  run r2_$k 2
done
load1=$(cut -d' ' -f1 /proc/loadavg)
/usr/bin/python3 - "$work" "$cycles" "$repeats" "$(git rev-parse --short=12 HEAD)" "$load0" "$load1" <<'PY'
import csv, json, platform, statistics, sys
work, cycles, repeats, commit, load0, load1 = sys.argv[1:7]
cycles, repeats = int(cycles), int(repeats)
def per_cycle(name):
    rows = list(csv.DictReader(open(f"{work}/{name}/history.csv")))
    # Loop time only (set-up and wall distance excluded): cycle 1 to the last.
    return (float(rows[-1]["wall_s"]) - float(rows[0]["wall_s"])) / (len(rows) - 1)
t1 = [per_cycle(f"r1_{k}") for k in range(1, repeats + 1)]
t2 = [per_cycle(f"r2_{k}") for k in range(1, repeats + 1)]
eff = [a / (2 * b) for a, b in zip(t1, t2)]
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
s = json.load(open(f"{work}/r2_1/summary.json"))
out = {"commit": commit, "device": cpu, "case": "rae2822_case9_sa", "grid": "624x144",
       "cells": s["cells"], "cycles": cycles, "multigrid_levels": s["multigrid_levels"],
       "seconds_per_cycle_1_rank": t1, "seconds_per_cycle_2_ranks": t2,
       "efficiency_2_ranks": eff, "efficiency_median": statistics.median(eff),
       "load_average_before_after": [float(load0), float(load1)]}
json.dump(out, open("perf/results/rans_scaling.json", "w"), indent=2)
print(f"RANS-SA 624x144 ({s['cells']} cells), {cycles} cycles, {cpu}, load {load0} -> {load1}")
for k in range(repeats):
    print(f"  repeat {k+1}: 1 rank {t1[k]*1e3:8.1f} ms/cycle, 2 ranks {t2[k]*1e3:8.1f} ms/cycle, efficiency {100*eff[k]:.0f}%")
print(f"  median efficiency {100*statistics.median(eff):.0f}% (min {100*min(eff):.0f}%, max {100*max(eff):.0f}%)")
PY
