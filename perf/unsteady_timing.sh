#!/usr/bin/env bash
# Wall time of one strongly coupled real time step (inner multigrid cycles and
# structure updates included) and of a whole V_F run of the Isogai case,
# written as JSON (with the commit and the device) to
# perf/results/unsteady_<case>_<threads>t.json.
#
# usage: perf/unsteady_timing.sh [CASE.toml] [STEPS] [--full]
#   CASE   default inputs/isogai_euler_m0825_vf060.toml
#   STEPS  coupled real steps timed after the release (default 8)
#   --full also run the whole case and time it (hours on 2 cores at 288 x 64)
# Without --full the whole-run time is the measured steady start plus the
# per-step time of the free phase times the case's step count (the forced
# release steps cost about as much as free ones).
set -euo pipefail
cd "$(dirname "$0")/.."
case=${1:-inputs/isogai_euler_m0825_vf060.toml}
steps=${2:-8}
full=${3:-}
bin=${OSPREY_BIN:-build/src/driver/osprey}
t=${OMP_NUM_THREADS:-2}
name=$(basename "$case" .toml)
work=$(mktemp -d)
mkdir -p perf/results
# A short run whose forced phase ends after 2 steps, then `steps` coupled steps.
OMP_NUM_THREADS=$t OMP_PROC_BIND=spread OMP_PLACES=threads "$bin" run "$case" -o "$work/short" --quiet \
  --set output.plots=false --set unsteady.checkpoint_interval=0 \
  --set motion.release_periods=0.0625 --set unsteady.steps_per_period=32 \
  --set "unsteady.periods=$(/usr/bin/python3 -c "print((2 + $steps) / 32)")"
if [[ $full == --full ]]; then
  OMP_NUM_THREADS=$t OMP_PROC_BIND=spread OMP_PLACES=threads "$bin" run "$case" -o "$work/full" --quiet \
    --set output.plots=false
fi
/usr/bin/python3 - "$work" "$case" "$t" "perf/results/unsteady_${name}_${t}t.json" "$bin" \
  "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" \
  "$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)" <<'PY'
import json, os, re, sys
work, case, threads, out, binary, commit, cpu = sys.argv[1:8]
s = json.load(open(os.path.join(work, "short", "summary.json")))
steady_s = s["wall_seconds"] - s["loop_seconds"]
per_step = s["seconds_per_step"]
res = {"case": case, "commit": commit, "device": f"CPU {cpu}, OpenMP {threads} thread(s)",
       "threads": int(threads), "cells": s["cells"],
       "multigrid_levels": s["multigrid_levels"],
       "seconds_per_coupled_step": per_step,
       "inner_cycles_per_step": s["inner_cycles_mean"],
       "seconds_per_cycle": per_step / max(s["inner_cycles_mean"], 1e-9),
       "steady_start_seconds": steady_s}
full = os.path.join(work, "full", "summary.json")
if os.path.exists(full):
    f = json.load(open(full))
    res["whole_run_seconds"] = f["wall_seconds"]
    res["whole_run_steps"] = f["real_steps"]
    res["whole_run_measured"] = True
else:
    txt = open(case).read()
    def val(key, default):
        m = re.search(r"^\s*" + key + r"\s*=\s*([0-9.eE+-]+)", txt, re.M)
        return float(m.group(1)) if m else default
    nsteps = round(val("steps_per_period", 64) * val("periods", 5.0))
    res["whole_run_steps"] = nsteps
    res["whole_run_seconds"] = steady_s + nsteps * per_step
    res["whole_run_measured"] = False
json.dump(res, open(out, "w"), indent=2)
print(json.dumps(res, indent=2))
PY
rm -rf "$work"
