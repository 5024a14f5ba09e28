// The only place that knows which Kokkos version Osprey is built against.
// Osprey builds with Kokkos 3.4 (Debian's Trilinos sources, CI) and 4.x
// (clusters, CUDA/HIP). Differences handled here:
//  * math functions: Kokkos::Experimental::sqrt (3.x) vs Kokkos::sqrt (>= 3.7/4.x);
//  * execution-space concurrency: static in 3.x, a member in 4.x;
//  * initialisation arguments are passed through argc/argv (works in both);
//  * switching off the reference counting of View copies (UntrackedViews).
#pragma once
// Sources marked osprey_host_only (CMake) include toml++, CLI11 and other
// host-only libraries and are compiled as C++ on every back-end: Kokkos must
// not reach them (docs/gpu.md).
#if defined(OSPREY_HOST_ONLY_TU)
#error "a host-only source (osprey_host_only in CMake) includes Kokkos"
#endif
#include <Kokkos_Core.hpp>

#if KOKKOS_VERSION >= 30700
#define OSPREY_KOKKOS_MATH_NS Kokkos
#else
#define OSPREY_KOKKOS_MATH_NS Kokkos::Experimental
#endif

namespace osprey::kmath {
using OSPREY_KOKKOS_MATH_NS::atan2;
using OSPREY_KOKKOS_MATH_NS::cos;
using OSPREY_KOKKOS_MATH_NS::exp;
using OSPREY_KOKKOS_MATH_NS::fabs;
using OSPREY_KOKKOS_MATH_NS::fmax;
using OSPREY_KOKKOS_MATH_NS::fmin;
using OSPREY_KOKKOS_MATH_NS::log;
using OSPREY_KOKKOS_MATH_NS::pow;
using OSPREY_KOKKOS_MATH_NS::sin;
using OSPREY_KOKKOS_MATH_NS::sqrt;
using OSPREY_KOKKOS_MATH_NS::tanh;

KOKKOS_INLINE_FUNCTION bool isfinite(double x) {
  return OSPREY_KOKKOS_MATH_NS::isfinite(x);
}
}  // namespace osprey::kmath

namespace osprey::compat {
template <class ExecSpace>
inline int concurrency() {
#if KOKKOS_VERSION >= 40000
  return ExecSpace().concurrency();
#else
  return ExecSpace::concurrency();
#endif
}
}  // namespace osprey::compat

namespace osprey::compat {
// A host scope in which copies of Views do not count references, as in
// Kokkos' own copy of a functor into a launch. The host row loops
// (kokkos_types.hpp) copy their functor once per row so that the compiler
// sees its members as loop invariants; counted, each copy of its 10-25 Views
// was as many atomic increments and decrements of counts that all threads
// share. Nothing in such a scope may outlive the Views it copies.
class UntrackedViews {
  using Record = Kokkos::Impl::SharedAllocationRecord<void, void>;
  bool was_ = Record::tracking_enabled();

 public:
  UntrackedViews() { Record::tracking_disable(); }
  ~UntrackedViews() {
    if (was_) Record::tracking_enable();
  }
  UntrackedViews(const UntrackedViews&) = delete;
  UntrackedViews& operator=(const UntrackedViews&) = delete;
};
}  // namespace osprey::compat
