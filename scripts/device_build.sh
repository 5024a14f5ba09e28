#!/usr/bin/env bash
# Builds every target of Osprey (solver, tests, benchmarks) for a GPU back-end
# against a Kokkos 4.x that you built for it (docs/building-kokkos4.md), and,
# when the machine has such a device, runs the test suite on it.
#   Kokkos_ROOT=/path/to/kokkos-cuda scripts/device_build.sh cuda [--test] [-j N]
#   Kokkos_ROOT=/path/to/kokkos-hip  scripts/device_build.sh hip  [--test]
# Run it whenever src/kernels or a header they include changes (docs/gpu.md):
# the CPU build cannot see what only the device compilers reject. The build
# goes to build-<backend>/; its log to build-<backend>/device_build.log.
set -euo pipefail
cd "$(dirname "$0")/.."
backend=${1:-}
shift || true
case "$backend" in
  cuda | hip) ;;
  *) echo "usage: Kokkos_ROOT=... $0 cuda|hip [--test] [-j N]" >&2; exit 2 ;;
esac
run_tests=0
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --test) run_tests=1 ;;
    -j) jobs=$2; shift ;;
    *) echo "$0: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "${Kokkos_ROOT:-}" ] || [ ! -d "$Kokkos_ROOT" ]; then
  echo "$0: set Kokkos_ROOT to the install prefix of a Kokkos 4.x built for $backend" >&2
  exit 2
fi
dir=build-$backend
log=$dir/device_build.log
mkdir -p "$dir"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache
            -DCMAKE_HIP_COMPILER_LAUNCHER=ccache)
fi
start=$(date +%s)
{
  echo "commit $(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown), $(date -u +%FT%TZ)"
  echo "Kokkos_ROOT $Kokkos_ROOT"
  cmake --preset "$backend" -B "$dir" -DOSPREY_ENABLE_TESTS=ON -DOSPREY_ENABLE_PERF=ON "${launcher[@]}"
} >"$log" 2>&1 || { tail -n 30 "$log" >&2; echo "$0: configure failed ($log)" >&2; exit 1; }
if ! cmake --build "$dir" -j "$jobs" >>"$log" 2>&1; then
  grep -E "error|Error" "$log" | head -n 40 >&2
  echo "$0: the $backend build failed ($log)" >&2
  exit 1
fi
warnings=$(grep -c "warning" "$log" || true)
echo "$backend build of every target: done in $(($(date +%s) - start)) s, $warnings warning lines ($log)"
if [ "$run_tests" = 1 ]; then
  ctest --test-dir "$dir" --output-on-failure -j 1
fi
