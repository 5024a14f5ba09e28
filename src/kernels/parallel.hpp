// The communicator a case runs on. `osprey run` uses MPI_COMM_WORLD; `osprey
// sweep` splits the world into groups and points this at the group while the
// group runs a case, so the solver, its reductions and its outputs never name
// MPI_COMM_WORLD themselves. Without MPI every call answers as one rank.
#pragma once
#ifdef OSPREY_HAVE_MPI
#include <mpi.h>
#endif

namespace osprey::par {

#ifdef OSPREY_HAVE_MPI
// MPI_COMM_WORLD unless set_comm chose another (MPI_COMM_NULL resets).
MPI_Comm comm();
void set_comm(MPI_Comm c);
#endif
int rank();  // in comm(); 0 before MPI_Init
int size();  // of comm(); 1 before MPI_Init
inline bool root() {
  return rank() == 0;
}

// Sum / max of host values over comm() (no-ops on one rank).
double sum(double v);
double max(double v);
long sum(long v);

}  // namespace osprey::par
