#include "driver/ensemble.hpp"

#include "core/error.hpp"
#include "kernels/parallel.hpp"

namespace osprey::driver {

#ifdef OSPREY_HAVE_MPI

Ensemble::Ensemble(int group_size) {
  if (group_size < 1) throw InputError("ensemble: the group size must be at least 1");
  int wrank = 0, wsize = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &wrank);
  MPI_Comm_size(MPI_COMM_WORLD, &wsize);
  group_size_ = group_size;
  groups_ = (wsize + group_size - 1) / group_size;
  group_ = wrank / group_size;
  MPI_Comm_split(MPI_COMM_WORLD, group_, wrank, &comm_);
  MPI_Comm_rank(comm_, &group_rank_);
  MPI_Win_allocate(wrank == 0 ? sizeof(long) : 0, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD,
                   &counter_, &win_);
  restart();
}

Ensemble::~Ensemble() {
  MPI_Win_free(&win_);
  MPI_Comm_free(&comm_);
}

void Ensemble::restart() {
  int wrank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &wrank);
  // Everyone has taken its last item of the previous batch before the reset.
  MPI_Barrier(MPI_COMM_WORLD);
  if (wrank == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win_);
    *counter_ = 0;
    MPI_Win_unlock(0, win_);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

long Ensemble::next() {
  long k = 0;
  if (group_rank_ == 0) {
    const long one = 1;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win_);
    MPI_Fetch_and_op(&one, &k, MPI_LONG, 0, 0, MPI_SUM, win_);
    MPI_Win_unlock(0, win_);
  }
  MPI_Bcast(&k, 1, MPI_LONG, 0, comm_);
  return k;
}

std::vector<std::string> Ensemble::all_gather(const std::string& mine) const {
  int wsize = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &wsize);
  const int n = static_cast<int>(mine.size());
  std::vector<int> sizes(wsize), offsets(wsize, 0);
  MPI_Allgather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
  long long total = 0;
  for (int r = 0; r < wsize; ++r) {
    offsets[r] = static_cast<int>(total);
    total += sizes[r];
  }
  if (total > 2147483647LL) throw IoError("ensemble: more than 2 GiB of results in one batch");
  std::string all(static_cast<size_t>(total), '\0');
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  std::vector<std::string> out(wsize);
  for (int r = 0; r < wsize; ++r) out[r] = all.substr(offsets[r], sizes[r]);
  return out;
}

Ensemble::OnGroup::OnGroup(const Ensemble& e) {
  par::set_comm(e.comm_);
}
Ensemble::OnGroup::~OnGroup() {
  par::set_comm(MPI_COMM_NULL);
}

#else  // one process

Ensemble::Ensemble(int group_size) {
  if (group_size < 1) throw InputError("ensemble: the group size must be at least 1");
}
Ensemble::~Ensemble() = default;
void Ensemble::restart() {
  served_ = 0;
}
long Ensemble::next() {
  return served_++;
}
std::vector<std::string> Ensemble::all_gather(const std::string& mine) const {
  return {mine};
}
Ensemble::OnGroup::OnGroup(const Ensemble&) {}
Ensemble::OnGroup::~OnGroup() = default;

#endif

}  // namespace osprey::driver
