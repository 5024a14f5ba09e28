// Multigrid transfers: restriction conserves integrals exactly, prolongation
// reproduces linear fields exactly, on a randomly distorted grid (SPEC §6).
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/transfer.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField3;
using osprey::testing::HostField4;

namespace {
Geometry distorted(unsigned seed) {
  osprey::testing::BoxSpec s;
  s.ni = 32;
  s.nj = 16;
  s.distortion = 0.35;
  s.shear = 0.2;
  s.seed = seed;
  s.jmin = mesh::BcType::Wall;
  return build_geometry(osprey::testing::make_box(s));
}
}  // namespace

TEST(Transfer, RestrictionConservesIntegralsExactly) {
  Geometry f = distorted(3), c = coarsen_geometry(f);
  Field4 wf = make_field4("wf", f.ext, NVAR), wc = make_field4("wc", c.ext, NVAR);
  Field4 rc = make_field4("rc", c.ext, NVAR);
  osprey::testing::set_field4(
      wf, NVAR, [](int, int v, int j, int i) { return std::sin(0.3 * i + v) + 0.1 * j * j + 2.0; });
  restrict_volume_weighted(f, wf, c, wc, NVAR);
  restrict_sum(c, wf, rc, NVAR);
  Kokkos::fence();
  HostField4 hf(wf), hc(wc), hr(rc);
  HostField3 vf(f.vol), vc(c.vol);
  for (int v = 0; v < NVAR; ++v) {
    double If = 0, Ic = 0, Sf = 0, Sc = 0;
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 32; ++i) If += vf(0, j, i) * hf(0, v, j, i), Sf += hf(0, v, j, i);
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 16; ++i) Ic += vc(0, j, i) * hc(0, v, j, i), Sc += hr(0, v, j, i);
    EXPECT_NEAR(Ic, If, 1e-13 * std::fabs(If)) << "variable " << v;
    EXPECT_NEAR(Sc, Sf, 1e-13 * std::fabs(Sf)) << "variable " << v;
  }
}

TEST(Transfer, ProlongationReproducesLinearFieldsExactly) {
  Geometry f = distorted(5), c = coarsen_geometry(f);
  Field4 wts = prolongation_weights(f, c);
  Field4 dwc = make_field4("dwc", c.ext, NVAR), wf = make_field4("wf", f.ext, NVAR);
  // A linear function of position, sampled at the coarse centroids (ghosts included).
  HostField4 xc(c.xc), xf(f.xc);
  auto lin = [](int v, double x, double y) { return 1.0 + v + 2.5 * x - 1.5 * (v + 1) * y; };
  osprey::testing::set_field4(dwc, NVAR, [&](int b, int v, int j, int i) {
    if (j < -NG || j > 8 + NG - 1 || i < -NG || i > 16 + NG - 1) return 0.0;
    return lin(v, xc(b, 0, j, i), xc(b, 1, j, i));
  });
  prolong_add(f, wts, dwc, wf, NVAR);
  Kokkos::fence();
  HostField4 hw(wf);
  double worst = 0;
  for (int v = 0; v < NVAR; ++v)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 32; ++i)
        worst = std::max(worst, std::fabs(hw(0, v, j, i) - lin(v, xf(0, 0, j, i), xf(0, 1, j, i))));
  EXPECT_LT(worst, 1e-12);
  // On a uniform grid the weights are the classical 9/16, 3/16, 3/16, 1/16.
  osprey::testing::BoxSpec s;
  s.ni = 8;
  s.nj = 8;
  Geometry uf = build_geometry(osprey::testing::make_box(s)), uc = coarsen_geometry(uf);
  HostField4 uw(prolongation_weights(uf, uc));
  EXPECT_NEAR(uw(0, 0, 3, 3), 9.0 / 16, 1e-14);
  EXPECT_NEAR(uw(0, 1, 3, 3), 3.0 / 16, 1e-14);
  EXPECT_NEAR(uw(0, 2, 3, 3), 3.0 / 16, 1e-14);
  EXPECT_NEAR(uw(0, 3, 3, 3), 1.0 / 16, 1e-14);
}
