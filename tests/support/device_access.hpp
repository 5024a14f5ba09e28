// Host copies of device fields for test assertions (logical indices).
#pragma once
#include <random>

#include "kernels/gas.hpp"
#include "kernels/kokkos_types.hpp"

namespace osprey::testing {

struct HostField4 {
  Kokkos::View<Real****, Layout, HostSpace> h;
  explicit HostField4(const Field4& f)
      : h(Kokkos::create_mirror_view_and_copy(HostSpace(), f.view())) {}
  // Host-device like the point functions (load, store) that tests call with it;
  // it is only ever called on the host.
  KOKKOS_INLINE_FUNCTION Real operator()(int b, int v, int j, int i) const {
    return h(b, v, j + NG, i + NG);
  }
};
struct HostField3 {
  Kokkos::View<Real***, Layout, HostSpace> h;
  explicit HostField3(const Field3& f)
      : h(Kokkos::create_mirror_view_and_copy(HostSpace(), f.view())) {}
  KOKKOS_INLINE_FUNCTION Real operator()(int b, int j, int i) const { return h(b, j + NG, i + NG); }
};

// Writes a host lambda's values into a device field (logical indices, ghosts included).
template <class F>
void set_field4(const Field4& f, int nvar, const F& fn) {
  auto h = Kokkos::create_mirror_view(f.view());
  for (size_t b = 0; b < h.extent(0); ++b)
    for (int v = 0; v < nvar; ++v)
      for (size_t j = 0; j < h.extent(2); ++j)
        for (size_t i = 0; i < h.extent(3); ++i)
          h(b, v, j, i) = fn(int(b), v, int(j) - NG, int(i) - NG);
  Kokkos::deep_copy(f.view(), h);
}

// A uniform free stream (Mach `mach`, angle `alpha` [rad], rho = 1,
// p = 1/gamma) in w, every conserved variable of every cell and ghost scaled
// by 1 + amp * u, u uniform in [-1, 1) from rng.
inline void set_perturbed_free_stream(const Field4& w, const Gas& gas, double mach, double alpha,
                                      double amp, std::mt19937& rng) {
  FreeStream fs;
  fs.mach = mach;
  fs.alpha = alpha;
  fs.p = 1.0 / gas.gamma;
  const Cons c = gas.cons(fs.prim());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double base[NVAR] = {c.r, c.ru, c.rv, c.rE};
  set_field4(w, NVAR, [&](int, int v, int, int) { return base[v] * (1.0 + amp * u(rng)); });
}

}  // namespace osprey::testing
