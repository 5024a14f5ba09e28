#!/usr/bin/env bash
# Batched ensembles on the CPU (docs/batch.md): a batch of K coupled coarse
# Isogai runs (inputs/isogai_euler_coarse.toml, 144 x 32 = 4608 cells) in one
# solver on T threads (A) against the same K runs one after another on one
# thread (B), in case-steps (real steps of all cases) per second of the
# stepping loops. The runs alternate A B A B ... (ROUNDS of each), since the
# machine may be shared; the JSON has every round, the medians and their ratio.
#
# usage: perf/batch_bench.sh [K] [STEPS] [ROUNDS] [T]   (defaults 8 8 2 2)
# writes perf/results/batch_<K>x<T>t.json
set -euo pipefail
cd "$(dirname "$0")/.."
k=${1:-8}
steps=${2:-8}
rounds=${3:-2}
t=${4:-2}
bin=${BENCH_BATCH:-build/perf/bench_batch}
work=$(mktemp -d)
mkdir -p perf/results
for r in $(seq 1 "$rounds"); do
  OMP_NUM_THREADS=$t OMP_PROC_BIND=false "$bin" --mode batch --cases "$k" --steps "$steps" \
    --json "$work/a$r.json" >/dev/null
  OMP_NUM_THREADS=1 OMP_PROC_BIND=false "$bin" --mode single --cases "$k" --steps "$steps" \
    --json "$work/b$r.json" >/dev/null
done
/usr/bin/python3 - "$work" "$rounds" "perf/results/batch_${k}x${t}t.json" \
  "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" \
  "$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)" "$t" \
  "$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)" <<'PY'
import json, os, statistics, sys
work, rounds, out, commit, cpu, t, load = sys.argv[1:8]
a = [json.load(open(os.path.join(work, f"a{r}.json"))) for r in range(1, int(rounds) + 1)]
b = [json.load(open(os.path.join(work, f"b{r}.json"))) for r in range(1, int(rounds) + 1)]
ra = statistics.median(x["case_steps_per_second"] for x in a)
rb = statistics.median(x["case_steps_per_second"] for x in b)
res = {"commit": commit, "device": f"CPU {cpu}", "load_average_at_end": load,
       "case": a[0]["case"], "cells_per_case": a[0]["cells_per_case"], "cases": a[0]["cases"],
       "steps": a[0]["steps"],
       "batch": {"threads": int(t), "rounds": a, "median_case_steps_per_second": ra},
       "one_after_another": {"threads": 1, "rounds": b, "median_case_steps_per_second": rb},
       "speedup": ra / rb}
json.dump(res, open(out, "w"), indent=1)
print(json.dumps({"speedup": res["speedup"], "batch": ra, "one_after_another": rb}))
PY
rm -rf "$work"
