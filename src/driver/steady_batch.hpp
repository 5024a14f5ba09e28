// Steady cases of a sweep that differ only in their free stream (flow.mach,
// flow.alpha_deg) run as one batch (`osprey sweep --batch K`, docs/batch.md):
// one solver whose blocks are the cases' copies of the grid, each case with
// its own far field (and point vortex), residual reference, convergence test
// and outputs; each case writes what its own `osprey run` writes. Kokkos-free
// interface: the sweep command is host-only.
#pragma once
#include <string>
#include <vector>

namespace osprey::driver {

struct SweepCaseRun {
  std::string case_file, out;
  std::vector<std::string> sets;
};

// What a case must share with the others of its batch: its effective options
// with the free stream left out. Empty when the case cannot be batched (not
// steady, viscous, LU-SGS, a restart, or options that do not load; those run
// on their own, where their errors are reported).
std::string steady_batch_key(const SweepCaseRun& c);

// Runs the cases (equal keys) as one batch on this rank; returns each case's
// error text ("" for a case that finished). A batch whose state breaks runs its
// cases again one by one, so that each failing case reports its own fault.
// A stop signal ends the batch with Interrupted.
std::vector<std::string> run_steady_batch(const std::vector<SweepCaseRun>& cases, bool quiet);

}  // namespace osprey::driver
