#!/usr/bin/env bash
# Multigrid against the single-grid solver on the same case, side by side:
# wall time to an 8-order density-residual drop with 4 levels (W-cycle) and
# with 1 level, and their ratio. Writes perf/results/mg_speedup.json (commit,
# device, threads, cycles, work units, wall seconds).
# Usage: perf/mg_speedup.sh [CASE.toml] (default: the transonic NACA 0012 case)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${OSPREY_BIN:-build/src/driver/osprey}
case=${1:-inputs/naca0012_euler_m080_a125.toml}
threads=${OMP_NUM_THREADS:-$(nproc)}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
common=(--quiet --set run.residual_drop=8 --set run.max_iterations=200000
        --set output.plots=false --set output.flow_file=false)
OMP_NUM_THREADS=$threads "$bin" run "$case" -o "$out/mg" "${common[@]}"
OMP_NUM_THREADS=$threads "$bin" run "$case" -o "$out/sg" "${common[@]}" --set multigrid.levels=1
mkdir -p perf/results
/usr/bin/python3 - "$out" "$case" "$threads" "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" \
  "$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)" <<'PY'
import json, sys
out, case, threads, commit, cpu = sys.argv[1:6]
mg, sg = (json.load(open(f"{out}/{k}/summary.json")) for k in ("mg", "sg"))
r = {"case": case, "commit": commit, "device": f"CPU {cpu}, OpenMP {threads} thread(s)",
     "target_drop": 8.0,
     "multigrid": {k: mg[k] for k in ("multigrid_levels", "cycles", "work_units", "wall_seconds", "residual_drop", "cl", "cd")},
     "single_grid": {k: sg[k] for k in ("multigrid_levels", "cycles", "work_units", "wall_seconds", "residual_drop", "cl", "cd")}}
r["wall_time_ratio"] = sg["wall_seconds"] / mg["wall_seconds"]
r["work_unit_ratio"] = sg["work_units"] / mg["work_units"]
json.dump(r, open("perf/results/mg_speedup.json", "w"), indent=2)
print(f"multigrid ({mg['multigrid_levels']} levels): {mg['cycles']} cycles, {mg['work_units']:.0f} work units, {mg['wall_seconds']:.1f} s")
print(f"single grid: {sg['cycles']} steps, {sg['work_units']:.0f} work units, {sg['wall_seconds']:.1f} s")
print(f"speed-up in wall time to 8 orders: {r['wall_time_ratio']:.1f}x (work units {r['work_unit_ratio']:.1f}x)")
PY
