// Metric closure, volumes and agglomerated coarse levels (SPEC §3, §6).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "kernels/geometry.hpp"
#include "support/device_access.hpp"
#include "support/test_grids.hpp"

using namespace osprey;
using osprey::testing::HostField3;
using osprey::testing::HostField4;

namespace {

// max over interior cells of |sum of the outward face vectors|.
double max_closure(const Geometry& g) {
  HostField4 si(g.si), sj(g.sj);
  double worst = 0;
  for (int b = 0; b < g.ext.nb; ++b)
    for (int j = 0; j < g.ext.nj_h(b); ++j)
      for (int i = 0; i < g.ext.ni_h(b); ++i) {
        for (int c = 0; c < 2; ++c) {
          const double s =
              si(b, c, j, i + 1) - si(b, c, j, i) + sj(b, c, j + 1, i) - sj(b, c, j, i);
          worst = std::max(worst, std::fabs(s));
        }
      }
  return worst;
}

double total_volume(const Geometry& g) {
  HostField3 v(g.vol);
  double s = 0;
  for (int b = 0; b < g.ext.nb; ++b)
    for (int j = 0; j < g.ext.nj_h(b); ++j)
      for (int i = 0; i < g.ext.ni_h(b); ++i) s += v(b, j, i);
  return s;
}

}  // namespace

TEST(Geometry, MetricsCloseToRoundOffOnDistortedGrid) {
  osprey::testing::BoxSpec s;
  s.ni = 32;
  s.nj = 16;
  s.distortion = 0.4;
  s.shear = 0.3;
  Geometry g = build_geometry(osprey::testing::make_box(s));
  // Face vectors are O(1/32); the closure is an exact identity, so only round-off remains.
  EXPECT_LT(max_closure(g), 1e-16 * 64);
  // Distorting interior nodes keeps the boundary: the total area is exact.
  EXPECT_NEAR(total_volume(g), s.lx * s.ly, 1e-14);
}

TEST(Geometry, CoarseLevelsAgglomerateExactly) {
  osprey::testing::BoxSpec s;
  s.ni = 32;
  s.nj = 16;
  s.distortion = 0.4;
  s.seed = 7;
  Geometry g0 = build_geometry(osprey::testing::make_box(s));
  Geometry g1 = coarsen_geometry(g0);
  Geometry g2 = coarsen_geometry(g1);
  EXPECT_EQ(g2.ext.ni_h(0), 8);
  EXPECT_EQ(g2.ext.nj_h(0), 4);
  for (const Geometry* g : {&g1, &g2}) {
    EXPECT_LT(max_closure(*g), 1e-15);
    EXPECT_NEAR(total_volume(*g), s.lx * s.ly, 1e-14);
  }
  // A coarse volume is the sum of its four fine volumes, a coarse face the sum of two.
  HostField3 v0(g0.vol), v1(g1.vol);
  HostField4 si0(g0.si), si1(g1.si);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 16; ++i) {
      EXPECT_DOUBLE_EQ(v1(0, j, i), v0(0, 2 * j, 2 * i) + v0(0, 2 * j, 2 * i + 1) +
                                        v0(0, 2 * j + 1, 2 * i) + v0(0, 2 * j + 1, 2 * i + 1));
      EXPECT_DOUBLE_EQ(si1(0, 0, j, i), si0(0, 0, 2 * j, 2 * i) + si0(0, 0, 2 * j + 1, 2 * i));
    }
}

TEST(Geometry, GhostCellsMirrorAcrossWalls) {
  osprey::testing::BoxSpec s;
  s.ni = 8;
  s.nj = 8;
  s.jmin = mesh::BcType::Wall;
  Geometry g = build_geometry(osprey::testing::make_box(s));
  HostField4 xc(g.xc);
  HostField3 v(g.vol);
  for (int i = 0; i < 8; ++i)
    for (int l = 0; l < NG; ++l) {
      EXPECT_NEAR(xc(0, 1, -1 - l, i), -xc(0, 1, l, i), 1e-15);  // mirrored about y = 0
      EXPECT_NEAR(xc(0, 0, -1 - l, i), xc(0, 0, l, i), 1e-15);
      EXPECT_DOUBLE_EQ(v(0, -1 - l, i), v(0, l, i));
    }
}

TEST(Geometry, NonPositiveVolumeNamesTheCell) {
  osprey::testing::BoxSpec s;
  s.ni = 4;
  s.nj = 4;
  mesh::Grid grid = osprey::testing::make_box(s);
  // Fold cell (2, 1) by pushing node (3, 2) far to the left.
  grid.blocks[0].X(3, 2) = -1.0;
  try {
    build_geometry(grid);
    FAIL() << "a folded grid was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("block 0"), std::string::npos) << m;
    EXPECT_NE(m.find("non-positive volume"), std::string::npos) << m;
  }
}

TEST(Geometry, OddCellCountsRefuseToCoarsen) {
  osprey::testing::BoxSpec s;
  s.ni = 10;
  s.nj = 6;
  Geometry g = build_geometry(osprey::testing::make_box(s));
  Geometry g1 = coarsen_geometry(g);  // 5 x 3
  std::string why;
  EXPECT_FALSE(can_coarsen(g1, &why));
  EXPECT_NE(why.find("5 x 3"), std::string::npos) << why;
  EXPECT_THROW(coarsen_geometry(g1), InputError);
}
