#!/usr/bin/env bash
# The main job on a fresh Debian machine: installs the dependencies (once),
# builds Osprey (OpenMP), runs the steady quickstart case (transonic NACA 0012,
# seconds) and then the short aeroelastic demonstration (Isogai case A on a
# coarse grid: a growing response and its fitted growth rate, a few minutes).
# Idempotent. Arguments go to the steady run (e.g. --quiet).
set -euo pipefail
cd "$(dirname "$0")/.."
KOKKOS=$(scripts/bootstrap.sh | tail -n 1)
export OMP_PROC_BIND=${OMP_PROC_BIND:-spread} OMP_PLACES=${OMP_PLACES:-threads}
cmake --preset openmp -DKokkos_ROOT="$KOKKOS" -DOSPREY_ENABLE_TESTS=OFF >/dev/null
cmake --build build -j "$(nproc)" --target osprey
OMP_NUM_THREADS=${OMP_NUM_THREADS:-$(nproc)} \
  ./build/src/driver/osprey run inputs/quickstart.toml -o out/quickstart "$@"
# The demonstration's 4608-cell grid is too small to gain from a second
# thread (docs/unsteady.md, Timing): one thread unless told otherwise.
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} \
  ./build/src/driver/osprey run inputs/isogai_euler_demo.toml -o out/isogai_demo --quiet
python3 - out/isogai_demo/summary.json <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(f"aeroelastic demonstration (Isogai case A, M {d['mach']}, V_F {d['vf']}): growth rate "
      f"{d['growth_rate']:+.5f} per unit tau ({d['classification']}), "
      f"omega/omega_alpha {d['frequency_ratio']:.3f}")
print("  out/isogai_demo/: response.png (h/b and alpha with the fitted envelope), phase.png,")
print("  response.csv, summary.json; steady case: out/quickstart/cp.png, convergence.png")
PY
