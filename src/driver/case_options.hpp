// The case-file schema of `osprey run` and its translation into solver options.
// Every module declares its own section; this file gathers them (the option
// reference docs/options.md is generated from the result).
#pragma once
#include "driver/case_schema.hpp"
#include "driver/flow_solver.hpp"

namespace osprey::driver {

// Solver options from a validated case configuration.
SolverOptions solver_options(const Config& c);

}  // namespace osprey::driver
