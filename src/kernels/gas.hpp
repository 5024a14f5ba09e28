// Perfect-gas point functions (SPEC §2): conversions between conserved and
// primitive variables, sound speed, and the free-stream state of the
// non-dimensionalisation rho_inf = 1, a_inf = 1 (so |u_inf| = M, p_inf = 1/gamma).
#pragma once
#include "kernels/kokkos_types.hpp"

namespace osprey {

constexpr int NVAR = 4;  // rho, rho u, rho v, rho E

// std::fmin / std::fmax (IEEE minNum / maxNum: a NaN operand yields the
// other one; ties the first) written as comparisons: the same results, but
// the compiler can vectorise them (on x86 std::fmin is a library call, since
// the min instruction's NaN rule differs).
KOKKOS_FORCEINLINE_FUNCTION Real min_num(Real a, Real b) {
  return (a <= b || b != b) ? a : b;
}
KOKKOS_FORCEINLINE_FUNCTION Real max_num(Real a, Real b) {
  return (a >= b || b != b) ? a : b;
}

struct Cons {
  Real r, ru, rv, rE;
};
struct Prim {
  Real rho, u, v, p;
};

struct Gas {
  Real gamma = 1.4;
  KOKKOS_FORCEINLINE_FUNCTION Real gm1() const { return gamma - 1.0; }
  KOKKOS_FORCEINLINE_FUNCTION Real pressure(const Cons& c) const {
    return gm1() * (c.rE - 0.5 * (c.ru * c.ru + c.rv * c.rv) / c.r);
  }
  KOKKOS_FORCEINLINE_FUNCTION Prim prim(const Cons& c) const {
    const Real u = c.ru / c.r, v = c.rv / c.r;
    return {c.r, u, v, gm1() * (c.rE - 0.5 * c.r * (u * u + v * v))};
  }
  KOKKOS_FORCEINLINE_FUNCTION Cons cons(const Prim& q) const {
    return {q.rho, q.rho * q.u, q.rho * q.v, q.p / gm1() + 0.5 * q.rho * (q.u * q.u + q.v * q.v)};
  }
  KOKKOS_FORCEINLINE_FUNCTION Real sound_speed(const Prim& q) const {
    return kmath::sqrt(gamma * q.p / q.rho);
  }
};

// Free stream of the non-dimensionalisation (angle of attack in radians).
struct FreeStream {
  Real mach = 0.5, alpha = 0.0;
  Real rho = 1.0, p = 1.0 / 1.4;
  KOKKOS_FORCEINLINE_FUNCTION Real u() const { return mach * kmath::cos(alpha); }
  KOKKOS_FORCEINLINE_FUNCTION Real v() const { return mach * kmath::sin(alpha); }
  KOKKOS_FORCEINLINE_FUNCTION Prim prim() const { return {rho, u(), v(), p}; }
  Real q() const { return 0.5 * rho * mach * mach; }  // dynamic pressure
};

// Loads and stores of one cell's state from a (block, var, j, i) field.
template <class V>
KOKKOS_FORCEINLINE_FUNCTION Cons load(const V& w, int b, int j, int i) {
  return {w(b, 0, j, i), w(b, 1, j, i), w(b, 2, j, i), w(b, 3, j, i)};
}
template <class V>
KOKKOS_FORCEINLINE_FUNCTION void store(const V& w, int b, int j, int i, const Cons& c) {
  w(b, 0, j, i) = c.r;
  w(b, 1, j, i) = c.ru;
  w(b, 2, j, i) = c.rv;
  w(b, 3, j, i) = c.rE;
}

}  // namespace osprey
