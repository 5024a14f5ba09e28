// Wall-clock time per phase of the solver, for finding where the time of a
// (decomposed) run goes. Off unless OSPREY_PHASE_TIMES names a file prefix:
// then every rank accumulates the time of each named scope (per multigrid
// level where one is given) and writes PREFIX.rankN at exit, one line per
// scope: name, level, calls, total seconds, microseconds per call. Scopes may
// nest (times are inclusive). A scope first fences the device, so a timed run
// measures completed work; an untimed run pays one branch per scope.
#pragma once

namespace osprey::prof {

bool enabled();

class Scope {
 public:
  explicit Scope(const char* name, int level = -1);
  ~Scope() { stop(); }
  void stop();  // ends the scope before its end of block
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  const char* name_;
  int level_;
  double t0_ = -1.0;
};

}  // namespace osprey::prof
