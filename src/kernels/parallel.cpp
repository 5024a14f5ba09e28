#include "kernels/parallel.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/error.hpp"

namespace osprey::par {

namespace {
thread_local bool t_one_rank = false;
}  // namespace
OneRankScope::OneRankScope() : was_(t_one_rank) {
  t_one_rank = true;
}
OneRankScope::~OneRankScope() {
  t_one_rank = was_;
}

#ifdef OSPREY_HAVE_MPI
namespace {
MPI_Comm g_comm = MPI_COMM_NULL;
bool mpi_ready() {
  if (t_one_rank) return false;
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}
}  // namespace

MPI_Comm comm() {
  return g_comm == MPI_COMM_NULL ? MPI_COMM_WORLD : g_comm;
}
void set_comm(MPI_Comm c) {
  g_comm = c;
}

int rank() {
  int r = 0;
  if (mpi_ready()) MPI_Comm_rank(comm(), &r);
  return r;
}
int size() {
  int s = 1;
  if (mpi_ready()) MPI_Comm_size(comm(), &s);
  return s;
}
double sum(double v) {
  if (size() == 1) return v;
  double r = 0;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_SUM, comm());
  return r;
}
double max(double v) {
  if (size() == 1) return v;
  double r = 0;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, comm());
  return r;
}
long sum(long v) {
  if (size() == 1) return v;
  long r = 0;
  MPI_Allreduce(&v, &r, 1, MPI_LONG, MPI_SUM, comm());
  return r;
}
int max(int v) {
  if (size() == 1) return v;
  int r = 0;
  MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_MAX, comm());
  return r;
}
std::vector<double> gather_to_root(const std::vector<double>& mine, std::vector<int>* counts) {
  const int n = size();
  std::vector<int> cnt(n, 0), displs(n, 0);
  int mc = static_cast<int>(mine.size());
  if (n == 1) {
    if (counts) *counts = {mc};
    return mine;
  }
  MPI_Gather(&mc, 1, MPI_INT, cnt.data(), 1, MPI_INT, 0, comm());
  std::vector<double> all;
  if (rank() == 0) {
    for (int r = 1; r < n; ++r) displs[r] = displs[r - 1] + cnt[r - 1];
    all.resize(static_cast<size_t>(displs[n - 1]) + cnt[n - 1]);
  }
  MPI_Gatherv(mine.data(), mc, MPI_DOUBLE, all.data(), cnt.data(), displs.data(), MPI_DOUBLE, 0,
              comm());
  if (counts) *counts = cnt;
  return all;
}
std::vector<double> all_gather(const std::vector<double>& mine) {
  const int n = size();
  if (n == 1) return mine;
  std::vector<int> cnt(n, 0), displs(n, 0);
  int mc = static_cast<int>(mine.size());
  MPI_Allgather(&mc, 1, MPI_INT, cnt.data(), 1, MPI_INT, comm());
  for (int r = 1; r < n; ++r) displs[r] = displs[r - 1] + cnt[r - 1];
  std::vector<double> all(static_cast<size_t>(displs[n - 1]) + cnt[n - 1]);
  MPI_Allgatherv(mine.data(), mc, MPI_DOUBLE, all.data(), cnt.data(), displs.data(), MPI_DOUBLE,
                 comm());
  return all;
}
void broadcast(std::string& s) {
  if (size() == 1) return;
  unsigned long long len = s.size();
  MPI_Bcast(&len, 1, MPI_UNSIGNED_LONG_LONG, 0, comm());
  s.resize(static_cast<size_t>(len));
  // In chunks: MPI counts are int.
  const size_t chunk = size_t{1} << 30;
  for (size_t o = 0; o < s.size(); o += chunk)
    MPI_Bcast(s.data() + o, static_cast<int>(std::min(chunk, s.size() - o)), MPI_CHAR, 0, comm());
}
#else
int rank() {
  return 0;
}
int size() {
  return 1;
}
double sum(double v) {
  return v;
}
double max(double v) {
  return v;
}
long sum(long v) {
  return v;
}
int max(int v) {
  return v;
}
std::vector<double> gather_to_root(const std::vector<double>& mine, std::vector<int>* counts) {
  if (counts) *counts = {static_cast<int>(mine.size())};
  return mine;
}
std::vector<double> all_gather(const std::vector<double>& mine) {
  return mine;
}
void broadcast(std::string&) {}
#endif

namespace {

// Error kinds carried between ranks (0: none).
enum Kind : int { None = 0, Input, Divergence, Io, Interrupt, Other };

void rethrow(int kind, const std::string& msg, int sig) {
  switch (kind) {
    case Input:
      throw InputError(msg);
    case Divergence:
      throw DivergenceError(msg);
    case Io:
      throw IoError(msg);
    case Interrupt:
      throw Interrupted(sig, msg);
    default:
      throw std::runtime_error(msg);
  }
}

// Runs f, returning the kind and message of what it threw.
int attempt(const std::function<void()>& f, std::string& msg, int& sig) {
  try {
    f();
    return None;
  } catch (const InputError& e) {
    msg = e.what();
    return Input;
  } catch (const DivergenceError& e) {
    msg = e.what();
    return Divergence;
  } catch (const IoError& e) {
    msg = e.what();
    return Io;
  } catch (const Interrupted& e) {
    msg = e.what();
    sig = e.signal();
    return Interrupt;
  } catch (const std::exception& e) {
    msg = e.what();
    return Other;
  }
}

// Every rank learns the outcome of `from` (kind, message, signal) and throws it.
void share(int kind, std::string msg, int sig, int from) {
#ifdef OSPREY_HAVE_MPI
  if (size() > 1) {
    int v[2] = {kind, sig};
    MPI_Bcast(v, 2, MPI_INT, from, comm());
    kind = v[0], sig = v[1];
    if (kind == None) return;
    unsigned long long len = msg.size();
    MPI_Bcast(&len, 1, MPI_UNSIGNED_LONG_LONG, from, comm());
    msg.resize(static_cast<size_t>(len));
    MPI_Bcast(msg.data(), static_cast<int>(len), MPI_CHAR, from, comm());
  }
#else
  (void)from;
#endif
  if (kind != None) rethrow(kind, msg, sig);
}

}  // namespace

void root_only(const std::function<void()>& f) {
  std::string msg;
  int sig = 0;
  const int kind = rank() == 0 ? attempt(f, msg, sig) : None;
  share(kind, msg, sig, 0);
}

void every_rank(const std::function<void()>& f) {
  std::string msg;
  int sig = 0;
  const int kind = attempt(f, msg, sig);
  // The lowest failing rank speaks for all.
  int from = kind != None ? rank() : size();
#ifdef OSPREY_HAVE_MPI
  if (size() > 1) {
    int m = from;
    MPI_Allreduce(&m, &from, 1, MPI_INT, MPI_MIN, comm());
  }
#endif
  if (from == size()) return;
  share(kind, msg, sig, from);
}

}  // namespace osprey::par
