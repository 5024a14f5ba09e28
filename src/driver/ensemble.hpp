// Groups of ranks that share a queue of independent work items: `osprey sweep`
// (cases) and `osprey flutter-boundary` (coupled runs at (Mach, V_F)).
// MPI_COMM_WORLD is split into groups of `group_size` consecutive ranks (the
// last one may be smaller). The queue is a counter in a passive-target window
// on world rank 0 (MPI_Fetch_and_op): a group that finishes early takes the next
// item, with no dispatcher rank and no group waiting on the slowest. Without MPI
// there is one group of one rank and the queue simply counts.
#pragma once
#ifdef OSPREY_HAVE_MPI
#include <mpi.h>
#endif
#include <string>
#include <vector>

namespace osprey::driver {

class Ensemble {
 public:
  // Collective over MPI_COMM_WORLD.
  explicit Ensemble(int group_size);
  ~Ensemble();
  Ensemble(const Ensemble&) = delete;
  Ensemble& operator=(const Ensemble&) = delete;

  int group() const { return group_; }
  int groups() const { return groups_; }
  int group_size() const { return group_size_; }
  bool group_root() const { return group_rank_ == 0; }

  // Collective over the world: the queue starts again at item 0.
  void restart();
  // Collective over the group: the index of the group's next item (counts past the end).
  long next();

  // Bytes of every world rank, concatenated in rank order, on every rank
  // (collective over the world; the results of a batch, for example).
  std::vector<std::string> all_gather(const std::string& mine) const;

  // While alive, par::comm() is this group's communicator (the solver, its
  // reductions and outputs run on the group).
  class OnGroup {
   public:
    explicit OnGroup(const Ensemble& e);
    ~OnGroup();
    OnGroup(const OnGroup&) = delete;
    OnGroup& operator=(const OnGroup&) = delete;
  };

 private:
  int group_size_ = 1, groups_ = 1, group_ = 0, group_rank_ = 0;
#ifdef OSPREY_HAVE_MPI
  MPI_Comm comm_ = MPI_COMM_NULL;
  MPI_Win win_ = MPI_WIN_NULL;
  long* counter_ = nullptr;
#else
  long served_ = 0;
#endif
};

}  // namespace osprey::driver
