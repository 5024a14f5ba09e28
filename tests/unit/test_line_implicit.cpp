// The blocks of the line-implicit smoother (kernels/block4.hpp, lusgs.cpp):
// the convective flux Jacobian and the thin-layer viscous Jacobian against
// central differences of the fluxes they linearise, the matrix dissipation's
// |A| (its product on unit vectors) against the algebra of an absolute value
// (|A|^2 = A^2, |A| A = A |A| where no eigenvalue is limited), the block
// inverse, and the line-implicit step itself: linear in R for a fixed state,
// a zero residual leaves the state bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kernels/block4.hpp"
#include "kernels/lusgs.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField4;

namespace {

Real comp(const Cons& c, int k) {
  return k == 0 ? c.r : k == 1 ? c.ru : k == 2 ? c.rv : c.rE;
}
Cons shifted(const Cons& w, int k, Real h) {
  Cons s = w;
  (k == 0 ? s.r : k == 1 ? s.ru : k == 2 ? s.rv : s.rE) += h;
  return s;
}

// Random subsonic states around a free stream of Mach `mach`.
Cons random_state(std::mt19937& rng, const Gas& gas, Real mach) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FreeStream fs;
  fs.mach = mach * (1.0 + 0.3 * u(rng));
  fs.alpha = u(rng);
  fs.rho = 1.0 + 0.2 * u(rng);
  fs.p = (1.0 + 0.2 * u(rng)) / gas.gamma;
  return gas.cons(fs.prim());
}

// Central difference of f (Cons(Cons)) in component k, step h: the error is
// O(h^2 |f'''|) + O(eps |f| / h); with h = 1e-5 both are below 1e-9 of the
// entries here (states and fluxes of order one).
template <class F>
Real central(const F& f, const Cons& w, int r, int k, Real h) {
  return (comp(f(shifted(w, k, h)), r) - comp(f(shifted(w, k, -h)), r)) / (2.0 * h);
}
// Every entry of the block m against the central difference of f at w.
template <class F>
void expect_derivative(const Block4& m, const F& f, const Cons& w) {
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(m.a[r][k], central(f, w, r, k, 1e-5), 1e-8) << "entry " << r << k;
}

}  // namespace

TEST(LineImplicit, FluxJacobianMatchesCentralDifferences) {
  const Gas gas;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 20; ++t) {
    const Cons w = random_state(rng, gas, 0.6);
    const Real sx = u(rng), sy = u(rng), vg = 0.3 * u(rng);
    const auto f = [&](const Cons& x) { return convective_flux(gas, x, sx, sy, vg); };
    expect_derivative(flux_jacobian(gas, w, sx, sy, vg), f, w);
  }
}

// The thin-layer viscous flux of a face as a function of one side's state W
// (the other side fixed at zero velocity and internal energy, which drops out
// of the derivative), written in primitive variables: momentum
// kmu (u + n (n . u) / 3), energy ub . F_mom + kh e with the work term's
// velocity ub held fixed (thin_layer_viscous_jacobian takes ub = u(W)).
TEST(LineImplicit, ThinLayerViscousJacobianMatchesCentralDifferences) {
  const Gas gas;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 20; ++t) {
    const Cons w = random_state(rng, gas, 0.5);
    const Real th = 3.14159 * u(rng), nx = std::cos(th), ny = std::sin(th);
    const Real kmu = 0.5 + 0.4 * u(rng), kh = 0.8 + 0.5 * u(rng);
    const Real ub = w.ru / w.r, vb = w.rv / w.r;
    const auto f = [&](const Cons& x) {
      const Real uu = x.ru / x.r, vv = x.rv / x.r;
      const Real e = x.rE / x.r - 0.5 * (uu * uu + vv * vv);
      const Real un = nx * uu + ny * vv;
      const Real fx = kmu * (uu + nx * un / 3.0), fy = kmu * (vv + ny * un / 3.0);
      return Cons{0.0, fx, fy, ub * fx + vb * fy + kh * e};
    };
    expect_derivative(thin_layer_viscous_jacobian(w, nx, ny, kmu, kh), f, w);
  }
}

// |A_n| from AbsJacobian::times (the matrix dissipation's own product) for
// states whose eigenvalues u_n - vg, u_n - vg +- c all exceed the limits vn
// and vl times the spectral radius: then |A| = R |Lambda| R^-1 exactly, so
// |A|^2 = A^2 and |A| A = A |A| with A = flux_jacobian / |S| (eigenvalues of
// the relative normal velocity). A wrong eigenvalue or eigenvector term
// breaks both.
TEST(LineImplicit, MatrixDissipationIsTheAbsoluteFluxJacobian) {
  const Gas gas;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tested = 0;
  for (int t = 0; t < 40; ++t) {
    const Cons w = random_state(rng, gas, 0.5);
    const Real sx = u(rng), sy = u(rng), vg = 0.1 * u(rng);
    const Real len = std::sqrt(sx * sx + sy * sy);
    const Prim q = gas.prim(w);
    const Real c = gas.sound_speed(q), vr = (q.u * sx + q.v * sy - vg) / len;
    const Real vn = 0.25, vl = 0.025, rad = std::fabs(vr) + c;
    if (std::fabs(vr) < 1.5 * vl * rad || std::fabs(std::fabs(vr) - c) < 1.5 * vn * rad) continue;
    ++tested;
    Block4 ab;
    const Real m[4] = {w.r, w.ru, w.rv, w.rE};
    for (int k = 0; k < 4; ++k) {
      const Real dd[4] = {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0,
                          k == 3 ? 1.0 : 0.0};
      const Cons col = AbsJacobian(gas, vn, vl, m, sx, sy, vg, 1.0, 1.0).times(dd);
      for (int r = 0; r < 4; ++r) ab.a[r][k] = comp(col, r);
    }
    // The block form equals the product on the unit vectors.
    Block4 mb;
    AbsJacobian(gas, vn, vl, m, sx, sy, vg, 1.0, 1.0).matrix(1.0, mb.a);
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(mb.a[r][k], ab.a[r][k], 1e-13 * (1.0 + std::fabs(ab.a[r][k])));
    const Block4 a = flux_jacobian(gas, w, sx, sy, vg);
    const Block4 aa = multiply(a, a), bb = multiply(ab, ab);
    const Block4 x = multiply(ab, a), y = multiply(a, ab);
    Real scale = 0.0;
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) scale = std::fmax(scale, std::fabs(aa.a[r][k]));
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(bb.a[r][k], aa.a[r][k], 1e-12 * scale) << "entry " << r << k;
        EXPECT_NEAR(x.a[r][k], y.a[r][k], 1e-12 * scale) << "entry " << r << k;
      }
  }
  EXPECT_GE(tested, 10);
}

TEST(LineImplicit, InverseTimesBlockIsTheIdentity) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 20; ++t) {
    Block4 m;
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) m.a[r][k] = u(rng) + (r == k ? 0.2 : 0.0);
    // Some blocks with a zero leading entry (no pivot of an elimination).
    if (t % 4 == 0) m.a[0][0] = 0.0;
    const Block4 p = multiply(inverse(m), m);
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(p.a[r][k], r == k ? 1.0 : 0.0, 1e-11);
  }
}

namespace {

struct LineCase {
  Geometry g;
  FlowFields f;
  Gas gas;
};

// A distorted box (a slip wall at j = 0), a perturbed uniform flow and
// random residuals of size `scale`; the line field allocated.
LineCase make_line_case(double scale, int seed) {
  osprey::testing::BoxSpec s;
  s.ni = 11;
  s.nj = 8;
  s.distortion = 0.3;
  s.jmin = mesh::BcType::Wall;
  LineCase st{build_geometry(osprey::testing::make_box(s)), {}, {}};
  st.f = make_flow_fields(st.g);
  st.f.lines = Kokkos::View<Real****, Layout, MemSpace>("lines", st.g.ext.nb, st.g.ext.nj_max,
                                                        st.g.ext.ni_max, LINE_VALUES);
  std::mt19937 rng(7);
  osprey::testing::set_perturbed_free_stream(st.f.w, st.gas, 0.6, 0.1, 0.05, rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::mt19937 rr(seed);
  osprey::testing::set_field4(st.f.res, NVAR, [&](int, int, int, int) { return scale * u(rr); });
  compute_cell_aux(st.g, st.f, st.gas);
  st.f.time_coef = 0.4;
  Kokkos::fence();
  return st;
}

// dW of one line-implicit step (the state restored afterwards).
std::vector<double> line_update(LineCase& st, const DissipationParams& dp) {
  Field4 w0("w0", {0, 0}, {0, NVAR - 1}, {st.f.w.begin(2), st.f.w.end(2) - 1},
            {st.f.w.begin(3), st.f.w.end(3) - 1});
  Kokkos::deep_copy(w0.view(), st.f.w.view());
  LusgsParams lp;
  lp.lines = true;
  lp.max_change = 1e9;  // no under-relaxation: the linear step alone
  lusgs_step(st.g, st.f, st.gas, lp, dp, 1e4);
  Kokkos::fence();
  const HostField4 a(st.f.w), b(w0);
  std::vector<double> d;
  for (int v = 0; v < NVAR; ++v)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 11; ++i) d.push_back(a(0, v, j, i) - b(0, v, j, i));
  Kokkos::deep_copy(st.f.w.view(), w0.view());
  return d;
}

}  // namespace

// For a fixed state the step is dW = -M^-1 R with M the factored line
// operator, except that the i-couplings are matrix-free (F(W + dW) - F(W)),
// second order in dW: with residuals of 1e-7 (|dW| ~ 1e-7) that term and the
// round-off of W + dW - W (1e-16 of W) are below 1e-6 of dW, so
// dW(R1 + R2) = dW(R1) + dW(R2) to 1e-5 of dW. A line solve that read a stale
// scratch value or a neighbour out of order errs at order one, and so does
// a repeated step on the same fields; both dissipation forms.
TEST(LineImplicit, StepIsLinearInTheResidual) {
  for (const bool matrix : {false, true}) {
    DissipationParams dp;
    dp.matrix = matrix;
    LineCase a = make_line_case(1e-7, 21), b = make_line_case(1e-7, 22), s = make_line_case(0, 0);
    {
      const HostField4 ra(a.f.res), rb(b.f.res);
      osprey::testing::set_field4(
          s.f.res, NVAR, [&](int, int v, int j, int i) { return ra(0, v, j, i) + rb(0, v, j, i); });
    }
    const auto da = line_update(a, dp), db = line_update(b, dp), ds = line_update(s, dp);
    // Again on the same fields, whose scratch (dW, the line factors, the
    // elimination's intermediates) now holds the first step's values: a
    // read of a value not written in this step shows as a difference.
    const auto da2 = line_update(a, dp);
    for (size_t k = 0; k < da.size(); ++k) ASSERT_EQ(da2[k], da[k]) << "entry " << k;
    double scale = 0.0;
    for (double x : ds) scale = std::fmax(scale, std::fabs(x));
    ASSERT_GT(scale, 0.0);
    for (size_t k = 0; k < ds.size(); ++k)
      EXPECT_NEAR(ds[k], da[k] + db[k], 1e-5 * scale) << "matrix " << matrix << " entry " << k;
  }
}

TEST(LineImplicit, ZeroResidualLeavesTheStateUnchanged) {
  for (const bool matrix : {false, true}) {
    DissipationParams dp;
    dp.matrix = matrix;
    LineCase st = make_line_case(0.0, 1);
    const auto d = line_update(st, dp);
    for (double x : d) EXPECT_EQ(x, 0.0);
  }
}
