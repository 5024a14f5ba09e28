#include "kernels/phase_timer.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <utility>

#include "kernels/kokkos_types.hpp"
#include "kernels/parallel.hpp"

namespace osprey::prof {
namespace {

struct Entry {
  long calls = 0;
  double seconds = 0.0;
};

struct Table {
  std::string prefix;
  int rank = -1;  // taken at the first scope (after MPI_Init)
  std::map<std::pair<std::string, int>, Entry> entries;
  Table() {
    const char* e = std::getenv("OSPREY_PHASE_TIMES");
    if (e && e[0]) prefix = e;
  }
  ~Table() {
    if (prefix.empty() || entries.empty()) return;
    std::ofstream out(prefix + ".rank" + std::to_string(rank));
    out << "# phase level calls seconds us_per_call\n";
    for (auto& [key, v] : entries)
      out << key.first << ' ' << key.second << ' ' << v.calls << ' ' << v.seconds << ' '
          << 1e6 * v.seconds / static_cast<double>(v.calls) << '\n';
  }
};

Table& table() {
  static Table t;
  return t;
}

double now() {
  using C = std::chrono::steady_clock;
  return std::chrono::duration<double>(C::now().time_since_epoch()).count();
}

}  // namespace

bool enabled() {
  static const bool on = !table().prefix.empty();
  return on;
}

Scope::Scope(const char* name, int level) : name_(name), level_(level) {
  if (!enabled()) return;
  Kokkos::fence();
  t0_ = now();
}

void Scope::stop() {
  if (t0_ < 0.0) return;
  Kokkos::fence();
  Table& t = table();
  if (t.rank < 0) t.rank = par::rank();
  Entry& e = t.entries[{name_, level_}];
  ++e.calls;
  e.seconds += now() - t0_;
  t0_ = -1.0;
}

}  // namespace osprey::prof
