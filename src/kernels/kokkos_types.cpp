#include "kernels/kokkos_types.hpp"

#include <cstdlib>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace osprey {
namespace {

struct Thresholds {
  long t[3] = {kSerialCells, kSerialFaces, kSerialLines};
};

Thresholds read_thresholds() {
  Thresholds th;
  const char* e = std::getenv("OSPREY_SERIAL_WORK");
  if (!e || !*e) return th;
  const InputError bad("OSPREY_SERIAL_WORK='" + std::string(e) +
                       "': expected three non-negative integers CELLS,FACES,LINES");
  std::istringstream in(e);
  std::string item;
  int k = 0;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (k >= 3 || item.empty() || *end != '\0' || v < 0) throw bad;
    th.t[k++] = v;
  }
  if (k != 3) throw bad;
  return th;
}

}  // namespace

long serial_work_threshold(LaunchKind kind) {
  static const Thresholds th = read_thresholds();
  return th.t[static_cast<int>(kind)];
}

}  // namespace osprey
