#include "kernels/parallel.hpp"

namespace osprey::par {

#ifdef OSPREY_HAVE_MPI
namespace {
MPI_Comm g_comm = MPI_COMM_NULL;
bool mpi_ready() {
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
#endif

}  // namespace osprey::par
