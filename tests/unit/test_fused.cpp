// The fused stage kernels against the separate kernels they replace, on
// random states of a C-grid (slip wall, wake cut, far field) and a box with
// symmetry planes: the fused residual (scalar and matrix dissipation, fine
// and coarse levels, static and moving grids, the three kinds of RK stage),
// the constant-coefficient smoothing and the fused update. The fused kernels
// use the same point functions in the same order, so the agreement asked
// for is round-off (it is in fact exact on this build).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kernels/flow_fields.hpp"
#include "mesh/airfoil.hpp"
#include "mesh/cgrid.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField3;
using osprey::testing::HostField4;

namespace {

mesh::Grid small_cgrid() {
  mesh::CGridSpec s;
  s.cells_airfoil = 48;
  s.cells_wake = 8;
  s.cells_normal = 16;
  s.far_field = 10.0;
  s.levels = 2;
  return mesh::make_cgrid(mesh::AirfoilCurve(mesh::naca64a_contour("64A010")), s);
}

mesh::Grid symmetry_box() {
  osprey::testing::BoxSpec s;
  s.ni = 24;
  s.nj = 12;
  s.distortion = 0.3;
  s.jmin = mesh::BcType::Symmetry;
  s.imax = mesh::BcType::Wall;
  return osprey::testing::make_box(s);
}

// Largest |a - b| over the interior cells, relative to the largest |a|.
double rel_diff4(const Geometry& g, const Field4& a, const Field4& b, int nvar = NVAR) {
  HostField4 ha(a), hb(b);
  double d = 0, m = 0;
  for (int k = 0; k < g.ext.nb; ++k)
    for (int v = 0; v < nvar; ++v)
      for (int j = 0; j < g.ext.nj_h(k); ++j)
        for (int i = 0; i < g.ext.ni_h(k); ++i) {
          d = std::max(d, std::fabs(ha(k, v, j, i) - hb(k, v, j, i)));
          m = std::max(m, std::fabs(ha(k, v, j, i)));
        }
  return m > 0 ? d / m : d;
}
double rel_diff3(const Geometry& g, const Field3& a, const Field3& b) {
  HostField3 ha(a), hb(b);
  double d = 0, m = 0;
  for (int k = 0; k < g.ext.nb; ++k)
    for (int j = 0; j < g.ext.nj_h(k); ++j)
      for (int i = 0; i < g.ext.ni_h(k); ++i) {
        d = std::max(d, std::fabs(ha(k, j, i) - hb(k, j, i)));
        m = std::max(m, std::fabs(ha(k, j, i)));
      }
  return m > 0 ? d / m : d;
}

Field4 copy4(const Field4& f, const std::string& name) {
  Field4 c(name, {f.begin(0), f.end(0) - 1}, {f.begin(1), f.end(1) - 1}, {f.begin(2), f.end(2) - 1},
           {f.begin(3), f.end(3) - 1});
  Kokkos::deep_copy(c.view(), f.view());
  return c;
}
Field3 copy3(const Field3& f, const std::string& name) {
  Field3 c(name, {f.begin(0), f.end(0) - 1}, {f.begin(1), f.end(1) - 1},
           {f.begin(2), f.end(2) - 1});
  Kokkos::deep_copy(c.view(), f.view());
  return c;
}

struct Case {
  Geometry g;
  FlowFields f;
  BoundaryParams bp;
  Gas gas;
  Field4 rd_old;
  Case(const mesh::Grid& grid, bool coarse, unsigned seed) {
    g = build_geometry(grid);
    if (coarse) g = coarsen_geometry(g);
    f = make_flow_fields(g);
    bp.far.fs.mach = 0.8;
    bp.far.fs.alpha = 2.0 * M_PI / 180.0;
    bp.gas = gas;
    // The free stream perturbed by up to 20 % in every variable: shocks'
    // worth of pressure differences, so the switch takes all its branches.
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Prim q0 = bp.far.fs.prim();
    osprey::testing::set_field4(f.w, NVAR, [&](int, int v, int, int) {
      Prim q = q0;
      q.rho *= 1.0 + 0.2 * u(rng);
      q.u += 0.2 * u(rng);
      q.v += 0.2 * u(rng);
      q.p *= 1.0 + 0.2 * u(rng);
      const Cons c = gas.cons(q);
      return v == 0 ? c.r : v == 1 ? c.ru : v == 2 ? c.rv : c.rE;
    });
    auto rnd = [&](int, int, int, int) { return 0.01 * u(rng); };
    osprey::testing::set_field4(f.rd, NVAR, rnd);
    osprey::testing::set_field4(f.forcing, NVAR, rnd);
    osprey::testing::set_field4(f.tsrc, NVAR, rnd);
    rd_old = copy4(f.rd, "rd_old");
    apply_boundary_conditions(g, f, bp);
    Kokkos::fence();
  }
  void make_moving(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    osprey::testing::set_field4(f.ug, 2, [&](int, int, int, int) { return u(rng); });
    auto h = Kokkos::create_mirror_view(f.vgi.view());
    for (size_t k = 0; k < h.size(); ++k) h.data()[k] = 0.01 * u(rng);
    Kokkos::deep_copy(f.vgi.view(), h);
    for (size_t k = 0; k < h.size(); ++k) h.data()[k] = 0.01 * u(rng);
    Kokkos::deep_copy(f.vgj.view(), h);
    f.moving = true;
    apply_boundary_conditions(g, f, bp);
    Kokkos::fence();
  }
};

struct Variant {
  bool matrix, coarse, moving;
  Real beta;
  bool dual_time;
};

void check_variant(const mesh::Grid& grid, const Variant& v) {
  SCOPED_TRACE(::testing::Message()
               << "matrix " << v.matrix << " coarse " << v.coarse << " moving " << v.moving
               << " beta " << v.beta << " dual time " << v.dual_time);
  Case t(grid, v.coarse, 7);
  if (v.moving) t.make_moving(11);
  if (v.dual_time) t.f.time_coef = 3.0 / (2.0 * 0.05);
  // The finest level carries no FAS forcing (the fused pass adds it on coarse levels).
  if (!v.coarse) Kokkos::deep_copy(t.f.forcing.view(), 0.0);
  DissipationParams dp;
  dp.matrix = v.matrix;
  dp.matrix_coarse = v.matrix;
  dp.coarse = v.coarse;
  dp.coarse_eps2 = 0.03;
  const bool diss = v.beta > 0.0;
  const Real cfl = 6.0;
  // Reference: the separate kernels, as FlowSolver ran them before fusion.
  compute_cell_aux(t.g, t.f, t.gas);
  local_time_step(t.g, t.f, cfl);
  if (diss) dissipation_fluxes(t.g, t.f, dp, t.gas);
  convective_fluxes(t.g, t.f, t.gas);
  wall_fluxes(t.g, t.f, t.bp);
  assemble_residual(t.g, t.f, diss, v.beta);
  stage_residual(t.g, t.f);
  Kokkos::fence();
  const Field4 res_ref = copy4(t.f.res, "res_ref"), rd_ref = copy4(t.f.rd, "rd_ref");
  const Field3 dt_ref = copy3(t.f.dt, "dt_ref");
  scale_residual(t.g, t.f, true);
  Kokkos::fence();
  const Field4 scaled_ref = copy4(t.f.res, "scaled_ref");

  // Fused, from the same R_d, with an unrelated dt and res to overwrite.
  Kokkos::deep_copy(t.f.rd.view(), t.rd_old.view());
  Kokkos::deep_copy(t.f.res.view(), 1e30);
  Kokkos::deep_copy(t.f.dt.view(), 1.0);
  compute_cell_aux(t.g, t.f, t.gas, cfl);  // with the time step
  ResidualStage st;
  st.dissipation = diss;
  st.beta = v.beta;
  fused_residual(t.g, t.f, dp, t.bp, t.gas, st);
  Kokkos::fence();
  EXPECT_LE(rel_diff4(t.g, res_ref, t.f.res), 1e-14);
  EXPECT_LE(rel_diff4(t.g, rd_ref, t.f.rd), 1e-14);
  EXPECT_LE(rel_diff3(t.g, dt_ref, t.f.dt), 1e-14);
  // The same with the smoothing's scaling.
  Kokkos::deep_copy(t.f.rd.view(), t.rd_old.view());
  st.scale = true;
  fused_residual(t.g, t.f, dp, t.bp, t.gas, st);
  Kokkos::fence();
  EXPECT_LE(rel_diff4(t.g, scaled_ref, t.f.res), 1e-14);
}

}  // namespace

TEST(Fused, ResidualEqualsSeparateKernelsOnRandomStates) {
  const mesh::Grid cgrid = small_cgrid(), box = symmetry_box();
  for (const mesh::Grid* grid : {&cgrid, &box})
    for (bool matrix : {false, true})
      for (bool coarse : {false, true})
        for (bool moving : {false, true})
          for (Real beta : {1.0, 0.56, 0.0})
            check_variant(*grid, {matrix, coarse, moving, beta, moving && beta == 0.56});
}

TEST(Fused, ResidualEqualsSeparateKernelsWithMartinelliScaling) {
  // The anisotropic scalings read both spectral radii at every face cell.
  for (bool matrix : {false, true}) {
    Case t(small_cgrid(), false, 3);
    Kokkos::deep_copy(t.f.forcing.view(), 0.0);  // the finest level
    DissipationParams dp;
    dp.matrix = matrix;
    dp.martinelli = true;
    dp.enthalpy = !matrix;
    compute_cell_aux(t.g, t.f, t.gas);
    dissipation_fluxes(t.g, t.f, dp, t.gas);
    convective_fluxes(t.g, t.f, t.gas);
    wall_fluxes(t.g, t.f, t.bp);
    assemble_residual(t.g, t.f, true, 1.0);
    stage_residual(t.g, t.f);
    Kokkos::fence();
    const Field4 res_ref = copy4(t.f.res, "res_ref");
    Kokkos::deep_copy(t.f.res.view(), 0.0);
    fused_residual(t.g, t.f, dp, t.bp, t.gas, ResidualStage{});
    Kokkos::fence();
    EXPECT_LE(rel_diff4(t.g, res_ref, t.f.res), 1e-14) << "matrix " << matrix;
  }
}

TEST(Fused, ConstantSmoothingEqualsTheGeneralLineSolve) {
  // With lam_i = lam_j the variable coefficient is one constant, so the
  // general solve (per-cell coefficients, stored d' and c') and the
  // tabulated in-place solve must give the same field, joined lines through
  // the wake cut included.
  Case t(small_cgrid(), false, 5);
  osprey::testing::set_field4(t.f.res, NVAR, [](int, int v, int j, int i) {
    return std::sin(0.37 * i + 1.1 * j + v) + 0.2 * std::cos(2.3 * i * j);
  });
  Kokkos::deep_copy(t.f.lam_i.view(), 1.0);
  Kokkos::deep_copy(t.f.lam_j.view(), 1.0);
  const Field4 r0 = copy4(t.f.res, "r0");
  SmoothingParams var;
  var.mode = Smoothing::Variable;
  var.cfl_ratio = 2.5;
  var.time_step_scaled = false;
  smooth_residual(t.g, t.f, var);
  Kokkos::fence();
  const Field4 ref = copy4(t.f.res, "ref");
  SmoothingParams con = var;
  con.mode = Smoothing::Constant;
  con.eps = smooth_eps(var, 1.0, 1.0);
  ASSERT_GT(con.eps, 0.5);
  Kokkos::deep_copy(t.f.res.view(), r0.view());
  smooth_residual(t.g, t.f, con);
  Kokkos::fence();
  EXPECT_LE(rel_diff4(t.g, ref, t.f.res), 1e-14);
}

TEST(Fused, UpdateWithCopyAndUnscalingEqualsTheSeparatePasses) {
  Case t(small_cgrid(), false, 9);
  t.f.time_coef = 20.0;
  compute_cell_aux(t.g, t.f, t.gas);
  local_time_step(t.g, t.f, 6.0);
  osprey::testing::set_field4(
      t.f.res, NVAR, [](int, int v, int j, int i) { return 1e-3 * std::sin(i + 2 * j + v); });
  const Field4 w_start = copy4(t.f.w, "w_start"), res0 = copy4(t.f.res, "res0");
  // Separate: W0 = W, res *= vol / dt, W = W0 - c res.
  Kokkos::deep_copy(t.f.w0.view(), t.f.w.view());
  scale_residual(t.g, t.f, false);
  rk_update(t.g, t.f, 0.25);
  Kokkos::fence();
  const Field4 w_ref = copy4(t.f.w, "w_ref");
  // Fused: one pass.
  Kokkos::deep_copy(t.f.w.view(), w_start.view());
  Kokkos::deep_copy(t.f.w0.view(), 0.0);
  Kokkos::deep_copy(t.f.res.view(), res0.view());
  rk_update(t.g, t.f, 0.25, true, true);
  Kokkos::fence();
  EXPECT_LE(rel_diff4(t.g, w_ref, t.f.w), 1e-15);
  EXPECT_LE(rel_diff4(t.g, w_start, t.f.w0), 0.0);
}
