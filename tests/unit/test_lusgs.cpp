// LU-SGS sweeps (kernels/lusgs.hpp): the update solves the factored system
// (D + L) D^-1 (D + U) dW = -R exactly (up to round-off), with the
// matrix-free off-diagonal products recomputed here on the host; a zero
// residual leaves the state bit-identical. The viscous variants add the
// thin-layer viscous radii lv = nu |S|^2 / V (docs/lusgs.md), recomputed here
// from the transport law independently of the kernel: the identity holds only
// if the kernel's diagonal is exactly V/dt + tc V + omega (c_i + c_j) +
// 2 (lv_i + lv_j) and its off-diagonal scalars 0.5 (omega c + 2 lv).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kernels/lusgs.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField3;
using osprey::testing::HostField4;

namespace {

struct LusgsCase {
  Geometry g;
  FlowFields f;
  Gas gas;
};

// A distorted box with a perturbed uniform flow, random residuals and random
// face grid speeds (a moving grid), spectral radii from the state.
LusgsCase make_setup(int ni, int nj, double residual_scale) {
  osprey::testing::BoxSpec s;
  s.ni = ni;
  s.nj = nj;
  s.distortion = 0.3;
  LusgsCase st{build_geometry(osprey::testing::make_box(s)), {}, {}};
  st.f = make_flow_fields(st.g);
  std::mt19937 rng(7);
  osprey::testing::set_perturbed_free_stream(st.f.w, st.gas, 0.7, 0.1, 0.05, rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  osprey::testing::set_field4(st.f.res, NVAR,
                              [&](int, int, int, int) { return residual_scale * u(rng); });
  auto set3 = [&](const Field3& f3, double scale) {
    auto h = Kokkos::create_mirror_view(f3.view());
    for (size_t j = 0; j < h.extent(1); ++j)
      for (size_t i = 0; i < h.extent(2); ++i) h(0, j, i) = scale * u(rng);
    Kokkos::deep_copy(f3.view(), h);
  };
  set3(st.f.vgi, 0.02);
  set3(st.f.vgj, 0.02);
  compute_cell_aux(st.g, st.f, st.gas);
  st.f.time_coef = 0.7;
  Kokkos::fence();
  return st;
}

// A host copy that does not alias the device view (on host backends the
// mirror of HostField4 is the view itself).
HostField4 snapshot(const Field4& f) {
  Field4 c("snapshot", {0, int(f.extent(0)) - 1}, {0, int(f.extent(1)) - 1},
           {f.begin(2), f.end(2) - 1}, {f.begin(3), f.end(3) - 1});
  Kokkos::deep_copy(c.view(), f.view());
  return HostField4(c);
}

Cons flux(const Gas& gas, const Cons& w, double sx, double sy, double vg) {
  return convective_flux(gas, w, sx, sy, vg);
}

}  // namespace

class LusgsScaling : public ::testing::TestWithParam<int> {};

TEST_P(LusgsScaling, SweepsSolveTheFactoredSystem) {
  const int ni = 10, nj = 7;
  LusgsCase st = make_setup(ni, nj, 1e-4);
  DissipationParams dp;
  dp.martinelli = GetParam() % 3 == 1;
  dp.matrix = GetParam() % 3 == 2;
  const bool viscous = GetParam() >= 3;
  LusgsParams lp;
  lp.omega = 1.3;
  lp.max_change = 10.0;  // no under-relaxation: the algebra alone
  const double cfl = 50.0;
  const HostField4 w0 = snapshot(st.f.w), r = snapshot(st.f.res);
  HostField4 si(st.g.si), sj(st.g.sj), sic(st.g.sic), sjc(st.g.sjc);
  HostField3 vol(st.g.vol), li(st.f.lam_i), lj(st.f.lam_j), vgi(st.f.vgi), vgj(st.f.vgj);
  // Viscosities with cell Reynolds numbers of order one, so that the viscous
  // radii are comparable to the inviscid ones (random laminar and eddy parts).
  LusgsViscous lvp;
  std::vector<double> lvi(ni * nj, 0.0), lvj(ni * nj, 0.0);
  if (viscous) {
    lvp.on = true;
    lvp.tr.mu_inf = 1e-3;
    lvp.c_visc = 3.0;
    lvp.mu_l = make_field3("mu_l", st.g.ext);
    lvp.mu_t = make_field4("mu_t", st.g.ext, 1);
    auto mu = Kokkos::create_mirror_view(lvp.mu_l.view());
    auto mt = Kokkos::create_mirror_view(lvp.mu_t.view());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> ml(ni * nj), mtt(ni * nj);
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const double s2 = sic(0, 0, j, i) * sic(0, 0, j, i) + sic(0, 1, j, i) * sic(0, 1, j, i);
        const double m = w0(0, 0, j, i) * li(0, j, i) * vol(0, j, i) / s2;
        ml[j * ni + i] = mu(0, j + NG, i + NG) = 0.2 * m * (0.5 + u(rng));
        mtt[j * ni + i] = mt(0, 0, j + NG, i + NG) = 0.4 * m * u(rng);
      }
    Kokkos::deep_copy(lvp.mu_l.view(), mu);
    Kokkos::deep_copy(lvp.mu_t.view(), mt);
    const double gam = lvp.tr.gamma, pr = lvp.tr.prandtl, prt = lvp.tr.prandtl_t;
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const double a = ml[j * ni + i], t = mtt[j * ni + i];
        const double nu = std::max(4.0 / 3.0 * (a + t), gam * (a / pr + t / prt)) / w0(0, 0, j, i);
        auto s2 = [&](const HostField4& s) {
          return s(0, 0, j, i) * s(0, 0, j, i) + s(0, 1, j, i) * s(0, 1, j, i);
        };
        lvi[j * ni + i] = nu * s2(sic) / vol(0, j, i);
        lvj[j * ni + i] = nu * s2(sjc) / vol(0, j, i);
      }
  }
  lusgs_step(st.g, st.f, st.gas, lp, dp, cfl, lvp);
  Kokkos::fence();
  HostField4 w1(st.f.w);
  auto ld = [](const HostField4& a, int j, int i) {
    return Cons{a(0, 0, j, i), a(0, 1, j, i), a(0, 2, j, i), a(0, 3, j, i)};
  };
  auto ci = [&](int j, int i) {
    return dp.matrix ? li(0, j, i) : diss_scale(dp.martinelli, dp.sigma, li(0, j, i), lj(0, j, i));
  };
  auto cj = [&](int j, int i) {
    return dp.matrix ? lj(0, j, i) : diss_scale(dp.martinelli, dp.sigma, lj(0, j, i), li(0, j, i));
  };
  auto lv = [&](int j, int i) { return lvi[j * ni + i] + lvj[j * ni + i]; };
  auto diag = [&](int j, int i) {
    return (li(0, j, i) + lj(0, j, i) + lvp.c_visc * lv(j, i)) / cfl + 0.7 * vol(0, j, i) +
           lp.omega * (ci(j, i) + cj(j, i)) + 2.0 * lv(j, i);
  };
  // Off-diagonal scalars: Rusanov and viscous parts of the neighbour.
  auto ki = [&](int j, int i) { return lp.omega * ci(j, i) + 2.0 * lvi[j * ni + i]; };
  auto kj = [&](int j, int i) { return lp.omega * cj(j, i) + 2.0 * lvj[j * ni + i]; };
  if (viscous) {
    // The viscous part is a sizeable share of the diagonal, or the test
    // could not see it.
    double share = 1.0;
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) share = std::min(share, 2.0 * lv(j, i) / diag(j, i));
    EXPECT_GT(share, 0.05);
  }
  // dW, and the off-diagonal product of a neighbour's increment.
  std::vector<Cons> dw(ni * nj), dws(ni * nj);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const Cons a = ld(w0, j, i), b = ld(w1, j, i);
      dw[j * ni + i] = {b.r - a.r, b.ru - a.ru, b.rv - a.rv, b.rE - a.rE};
    }
  auto offd = [&](const Cons& wn, const Cons& d, double sx, double sy, double vg, double c,
                  double out[NVAR]) {
    const Cons f1 =
        flux(st.gas, {wn.r + d.r, wn.ru + d.ru, wn.rv + d.rv, wn.rE + d.rE}, sx, sy, vg);
    const Cons f0 = flux(st.gas, wn, sx, sy, vg);
    const double df[NVAR] = {f1.r - f0.r, f1.ru - f0.ru, f1.rv - f0.rv, f1.rE - f0.rE};
    const double dd[NVAR] = {d.r, d.ru, d.rv, d.rE};
    for (int v = 0; v < NVAR; ++v) out[v] += 0.5 * (df[v] - c * dd[v]);
  };
  // Backward relation: D dW* = D dW + U(dW).
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      double u[NVAR] = {0, 0, 0, 0};
      if (i + 1 < ni)
        offd(ld(w0, j, i + 1), dw[j * ni + i + 1], si(0, 0, j, i + 1), si(0, 1, j, i + 1),
             vgi(0, j, i + 1), ki(j, i + 1), u);
      if (j + 1 < nj)
        offd(ld(w0, j + 1, i), dw[(j + 1) * ni + i], sj(0, 0, j + 1, i), sj(0, 1, j + 1, i),
             vgj(0, j + 1, i), kj(j + 1, i), u);
      const double d = diag(j, i);
      const Cons x = dw[j * ni + i];
      dws[j * ni + i] = {x.r + u[0] / d, x.ru + u[1] / d, x.rv + u[2] / d, x.rE + u[3] / d};
    }
  // Forward relation: D dW* + L(dW*) = -R, to round-off of the residual scale.
  double worst = 0, scale = 0;
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      double l[NVAR] = {0, 0, 0, 0};
      if (i > 0)
        offd(ld(w0, j, i - 1), dws[j * ni + i - 1], -si(0, 0, j, i), -si(0, 1, j, i), -vgi(0, j, i),
             ki(j, i - 1), l);
      if (j > 0)
        offd(ld(w0, j - 1, i), dws[(j - 1) * ni + i], -sj(0, 0, j, i), -sj(0, 1, j, i),
             -vgj(0, j, i), kj(j - 1, i), l);
      const Cons x = dws[j * ni + i];
      const double xs[NVAR] = {x.r, x.ru, x.rv, x.rE};
      for (int v = 0; v < NVAR; ++v) {
        worst = std::max(worst, std::fabs(diag(j, i) * xs[v] + l[v] + r(0, v, j, i)));
        scale = std::max(scale, std::fabs(r(0, v, j, i)));
      }
    }
  EXPECT_LT(worst, 1e-10 * scale) << "scale " << scale;
  // The increment is not trivially small: the test would see a missing term.
  double dmax = 0;
  for (const Cons& d : dw) dmax = std::max(dmax, std::fabs(d.r));
  EXPECT_GT(dmax, 1e-3 * scale);
}

// 0-2: Euler with the sum, Martinelli and matrix coefficients; 3-5: the same, viscous.
INSTANTIATE_TEST_SUITE_P(Lusgs, LusgsScaling, ::testing::Values(0, 1, 2, 3, 4, 5));

TEST(Lusgs, ZeroResidualLeavesTheStateUnchanged) {
  LusgsCase st = make_setup(9, 6, 0.0);
  const HostField4 w0 = snapshot(st.f.w);
  lusgs_step(st.g, st.f, st.gas, LusgsParams{}, DissipationParams{}, 1e6);
  Kokkos::fence();
  HostField4 w1(st.f.w);
  for (int v = 0; v < NVAR; ++v)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 9; ++i) EXPECT_EQ(w1(0, v, j, i), w0(0, v, j, i));
}

// The wavefront tiles of the sweeps (kokkos_types.hpp): for any tile size,
// every cell of every block of a pack (blocks of different sizes) is visited
// exactly once and after its lower neighbours. The recurrence
// x(i, j) = x(i-1, j) + 2 x(i, j-1) + 1 (x = 0 outside the block) holds exact
// integers, so a cell run before a neighbour or twice shows as a wrong value.
// (A free function: CUDA's extended lambdas may not live in a test's private
// TestBody.)
void run_wavefront_recurrence(const PackExtents& e, const WavefrontTiles& t, const Field3& x,
                              const Field3& visits) {
  for (int s = 0; s < t.planes(); ++s)
    for_each_wavefront_tile(
        "test_wavefront", e, t, s, KOKKOS_LAMBDA(int b, int i0, int i1, int j0, int j1) {
          for (int j = j0; j < j1; ++j)
            for (int i = i0; i < i1; ++i) {
              x(b, j, i) = x(b, j, i - 1) + 2.0 * x(b, j - 1, i) + 1.0;
              visits(b, j, i) += 1.0;
            }
        });
  Kokkos::fence();
}

TEST(Lusgs, WavefrontTilesMeetTheSweepDependencies) {
  PackExtents e;
  e.nb = 2;
  e.ni_max = 37;
  e.nj_max = 11;
  e.ni_h = Kokkos::View<int*, Layout, HostSpace>("ni_h", 2);
  e.nj_h = Kokkos::View<int*, Layout, HostSpace>("nj_h", 2);
  e.ni_h(0) = 37, e.nj_h(0) = 9, e.ni_h(1) = 20, e.nj_h(1) = 11;
  e.ni = IntView1("ni", 2);
  e.nj = IntView1("nj", 2);
  Kokkos::deep_copy(e.ni, e.ni_h);
  Kokkos::deep_copy(e.nj, e.nj_h);
  std::vector<double> want(2 * 11 * 37, 0.0);
  const auto at = [](int b, int j, int i) { return (b * 11 + j) * 37 + i; };
  for (int b = 0; b < 2; ++b)
    for (int j = 0; j < e.nj_h(b); ++j)
      for (int i = 0; i < e.ni_h(b); ++i)
        want[at(b, j, i)] = (i > 0 ? want[at(b, j, i - 1)] : 0.0) +
                            2.0 * (j > 0 ? want[at(b, j - 1, i)] : 0.0) + 1.0;
  const WavefrontTiles chosen = wavefront_tiles(e);
  for (const auto& [ti, tj] : {std::pair{1, 1}, std::pair{32, 8}, std::pair{5, 3},
                               std::pair{37, 11}, std::pair{chosen.ti, chosen.tj}}) {
    WavefrontTiles t;
    t.ti = ti, t.tj = tj;
    t.nti = (e.ni_max + ti - 1) / ti;
    t.ntj = (e.nj_max + tj - 1) / tj;
    const Field3 x = make_field3("x", e);
    const Field3 visits = make_field3("visits", e);
    run_wavefront_recurrence(e, t, x, visits);
    const HostField3 xh(x), vh(visits);
    for (int b = 0; b < 2; ++b)
      for (int j = 0; j < e.nj_h(b); ++j)
        for (int i = 0; i < e.ni_h(b); ++i) {
          ASSERT_EQ(vh(b, j, i), 1.0)
              << "tile " << ti << " x " << tj << " cell " << b << ' ' << j << ' ' << i;
          ASSERT_EQ(xh(b, j, i), want[at(b, j, i)])
              << "tile " << ti << " x " << tj << " cell " << b << ' ' << j << ' ' << i;
        }
  }
}
