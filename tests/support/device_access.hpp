// Host copies of device fields for test assertions (logical indices).
#pragma once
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

}  // namespace osprey::testing
