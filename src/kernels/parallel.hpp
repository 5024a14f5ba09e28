// The communicator a case runs on. `osprey run` uses MPI_COMM_WORLD; `osprey
// sweep` splits the world into groups and points this at the group while the
// group runs a case, so the solver, its reductions and its outputs never name
// MPI_COMM_WORLD themselves. Without MPI every call answers as one rank.
#pragma once
#ifdef OSPREY_HAVE_MPI
#include <mpi.h>
#endif
#include <functional>
#include <string>
#include <vector>

namespace osprey::par {

#ifdef OSPREY_HAVE_MPI
// MPI_COMM_WORLD unless set_comm chose another (MPI_COMM_NULL resets).
MPI_Comm comm();
void set_comm(MPI_Comm c);
#endif
int rank();  // in comm(); 0 before MPI_Init
int size();  // of comm(); 1 before MPI_Init

// In this scope this thread's par:: calls answer as rank 0 of one and make
// no MPI call: the threads of a batch's host partitions (host_partitions.hpp),
// which run on one rank, under MPI_THREAD_FUNNELED.
class OneRankScope {
  bool was_;

 public:
  OneRankScope();
  ~OneRankScope();
  OneRankScope(const OneRankScope&) = delete;
  OneRankScope& operator=(const OneRankScope&) = delete;
};
inline bool root() {
  return rank() == 0;
}

// Sum / max of host values over comm() (no-ops on one rank).
double sum(double v);
double max(double v);
long sum(long v);
int max(int v);

// Rank 0 receives the values of every rank one after the other in rank order
// (`counts`: how many came from each rank); the other ranks get nothing.
std::vector<double> gather_to_root(const std::vector<double>& mine,
                                   std::vector<int>* counts = nullptr);
// The values of every rank one after the other in rank order, on every rank.
std::vector<double> all_gather(const std::vector<double>& mine);
// Rank 0's string on every rank.
void broadcast(std::string& s);

// Errors of work that not every rank does. `root_only` runs f on rank 0 and
// `every_rank` on all; either way, when f throws on some rank, every rank then
// throws the same error (type and message of the lowest failing rank), so no
// rank goes on into a collective call that the failed one never makes (the
// hang of a root-only write at MPI_Finalize), and all exit with the same code.
void root_only(const std::function<void()>& f);
void every_rank(const std::function<void()>& f);

}  // namespace osprey::par
