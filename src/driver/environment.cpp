#include "environment.hpp"

#include <cstdlib>
#include <sstream>

#include <hdf5.h>
#ifdef OSPREY_HAVE_MPI
#include <mpi.h>
#endif

#include "kernels/kokkos_types.hpp"
#include "kernels/parallel.hpp"
#include "osprey/version.hpp"

namespace osprey::driver {

Environment::Environment(int& argc, char**& argv) {
#ifdef OSPREY_HAVE_MPI
  // Waiting ranks yield the core instead of spinning (Open MPI; users may set
  // their own): on shared or oversubscribed nodes a spinning rank steals the
  // core its peer needs to send the awaited message (2 ranks on this 2-core
  // machine under load: 0.44 s per cycle spinning, 0.09 s yielding).
  setenv("OMPI_MCA_mpi_yield_when_idle", "1", 0);
  // A run started without mpiexec (a singleton) would fork an orted daemon
  // that polls for the whole run (about 0.9 s of CPU in the first seconds,
  // counted in the run's user and system time); Osprey spawns no processes.
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
#endif
  // Kokkos warns when OpenMP binding is unset; an unbound default keeps
  // several ranks per node from fighting over cores. Users may set their own.
  setenv("OMP_PROC_BIND", "false", 0);
  Kokkos::initialize(argc, argv);
}

Environment::~Environment() {
  Kokkos::finalize();
#ifdef OSPREY_HAVE_MPI
  MPI_Finalize();
#endif
}

// The case communicator (kernels/parallel.hpp): the world for `osprey run`,
// the group of ranks running the current case in `osprey sweep`.
int Environment::rank() {
  return par::rank();
}

int Environment::size() {
  return par::size();
}

std::string version_line() {
  return std::string("osprey ") + OSPREY_VERSION_STRING + " (commit " + OSPREY_GIT_COMMIT + ")";
}

std::string build_info() {
  std::ostringstream os;
  os << version_line() << "\n";
  os << "Kokkos " << KOKKOS_VERSION / 10000 << "." << (KOKKOS_VERSION / 100) % 100 << "."
     << KOKKOS_VERSION % 100 << "\n";
  os << "  execution space (flow kernels): " << ExecSpace::name() << ", concurrency "
     << compat::concurrency<ExecSpace>() << "\n";
  os << "  backends compiled in:";
#ifdef KOKKOS_ENABLE_SERIAL
  os << " Serial";
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  os << " OpenMP";
#endif
#ifdef KOKKOS_ENABLE_THREADS
  os << " Threads";
#endif
#ifdef KOKKOS_ENABLE_CUDA
  os << " CUDA";
#endif
#ifdef KOKKOS_ENABLE_HIP
  os << " HIP";
#endif
  os << "\n";
#ifdef KOKKOS_ENABLE_OPENMP
  os << "  OpenMP threads: " << compat::concurrency<Kokkos::OpenMP>() << "\n";
#endif
#ifdef OSPREY_HAVE_MPI
  char lib[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(lib, &len);
  std::string l(lib, len);
  if (auto nl = l.find('\n'); nl != std::string::npos) l = l.substr(0, nl);
  int major = 0, minor = 0;
  MPI_Get_version(&major, &minor);
  os << "MPI " << major << "." << minor << ": " << l << ", ranks " << Environment::size() << "\n";
#else
  os << "MPI: not compiled in\n";
#endif
  unsigned hmaj = 0, hmin = 0, hrel = 0;
  H5get_libversion(&hmaj, &hmin, &hrel);
  os << "HDF5 " << hmaj << "." << hmin << "." << hrel;
#ifdef H5_HAVE_PARALLEL
  os << " (parallel)";
#endif
  os << "\n";
  return os.str();
}

}  // namespace osprey::driver
