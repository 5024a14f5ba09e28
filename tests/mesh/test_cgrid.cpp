// C-grid generation: topology and conventions, quality targets on the
// project's grids (NACA 0012 256 x 64, NACA 64A010 288 x 64, RAE 2822 from its
// coordinate file, a 512 x 128 RANS grid with y+ ~ 1) and on their multigrid
// levels, the redistribution that removes the hyperbolic grid's band of TE
// lines, the y+ wall-spacing estimate, the multigrid halving check and the
// quality report's definitions and errors.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "mesh/cgrid.hpp"
#include "mesh/quality.hpp"
#include "mesh/topology.hpp"

using namespace osprey;
using namespace osprey::mesh;

namespace {

// Largest deviation from 90 degrees between the j-lines and the wake cut.
double wake_orthogonality(const Block& b, int nw) {
  double dev = 0;
  for (int i = 1; i < nw; ++i) {
    double tx = b.X(i + 1, 0) - b.X(i - 1, 0), ty = b.Y(i + 1, 0) - b.Y(i - 1, 0);
    double nx = b.X(i, 1) - b.X(i, 0), ny = b.Y(i, 1) - b.Y(i, 0);
    double c = (tx * nx + ty * ny) / (std::hypot(tx, ty) * std::hypot(nx, ny));
    dev = std::max(dev, std::abs(90.0 - std::acos(c) * 180.0 / M_PI));
  }
  return dev;
}

// Largest ratio (>= 1) of the i-lengths of neighbouring cells, leaving out
// the pairs within 4 cells of the TE nodes in the first nj/4 layers (where
// the concave corner of the marched layers squeezes the cells next to the
// wake's geometric series: up to 1.37).
double stretch_i_away_from_te(const Block& b, int nw) {
  auto li = [&](int i, int j) {
    return 0.5 * (std::hypot(b.X(i + 1, j) - b.X(i, j), b.Y(i + 1, j) - b.Y(i, j)) +
                  std::hypot(b.X(i + 1, j + 1) - b.X(i, j + 1), b.Y(i + 1, j + 1) - b.Y(i, j + 1)));
  };
  double r = 1.0;
  for (int j = 0; j < b.nj; ++j)
    for (int i = 0; i + 1 < b.ni; ++i) {
      const bool te = std::min(std::abs(i + 1 - nw), std::abs(i + 1 - (b.ni - nw))) <= 4;
      if (te && 4 * j < b.nj) continue;
      const double q = li(i + 1, j) / li(i, j);
      r = std::max(r, std::max(q, 1.0 / q));
    }
  return r;
}

// Band indicator: max/min of the i-spacing along layer j over the airfoil's
// i-lines (the C part). The hyperbolic grid bunched the lines of the TE
// region into a band there (22 at nj/2, 66 at the outer boundary).
double c_part_spacing_ratio(const Block& b, int nw, int j) {
  double lo = 1e300, hi = 0.0;
  for (int i = nw; i < b.ni - nw; ++i) {
    const double e = std::hypot(b.X(i + 1, j) - b.X(i, j), b.Y(i + 1, j) - b.Y(i, j));
    lo = std::min(lo, e), hi = std::max(hi, e);
  }
  return hi / lo;
}

// Largest aspect ratio of the C part's cells for j >= j0 (the wake cells are
// long by construction: their length is the wake spacing).
double c_part_aspect_ratio(const Block& b, int nw, int j0) {
  double ar = 1.0;
  for (int j = j0; j < b.nj; ++j)
    for (int i = nw; i < b.ni - nw; ++i) {
      auto e = [&](int i0, int j0_, int i1, int j1) {
        return std::hypot(b.X(i1, j1) - b.X(i0, j0_), b.Y(i1, j1) - b.Y(i0, j0_));
      };
      const double li = 0.5 * (e(i, j, i + 1, j) + e(i, j + 1, i + 1, j + 1));
      const double lj = 0.5 * (e(i, j, i, j + 1) + e(i + 1, j, i + 1, j + 1));
      ar = std::max(ar, std::max(li, lj) / std::min(li, lj));
    }
  return ar;
}

// Multigrid level `level` (1 = the grid): every 2^(level-1)-th node, as the
// solver's agglomeration sees it; segments scaled accordingly.
Grid coarse_level(const Grid& g, int level) {
  const int f = 1 << (level - 1);
  Grid c = g;
  for (size_t k = 0; k < g.blocks.size(); ++k) {
    const Block& b = g.blocks[k];
    Block& d = c.blocks[k];
    d.resize(b.ni / f, b.nj / f);
    for (int j = 0; j <= d.nj; ++j)
      for (int i = 0; i <= d.ni; ++i) d.X(i, j) = b.X(f * i, f * j), d.Y(i, j) = b.Y(f * i, f * j);
    for (auto& s : d.segments) s.begin /= f, s.end /= f, s.donor_begin /= f;
  }
  return c;
}

// The targets of the smoothed grids (docs/mesh.md): no band, smooth spacing,
// moderate skew, on the grid and on its multigrid levels.
void expect_smooth_cgrid(const Grid& g, const CGridInfo& info, int nw, int levels,
                         double max_skew) {
  EXPECT_EQ(info.grid_method, "smoothed") << info.smoothing_note;
  const Block& b = g.blocks[0];
  QualityReport q = quality_report(g);
  EXPECT_LT(q.far_field_spacing_ratio, 1.05);  // uniform in arc length over the C part
  EXPECT_LT(q.far_field_spacing_ratio_all, 5.0);
  EXPECT_LT(q.far_field_spacing_max_adjacent, 1.06);
  EXPECT_LT(c_part_spacing_ratio(b, nw, b.nj / 2), 4.0);
  EXPECT_LT(c_part_spacing_ratio(b, nw, 3 * b.nj / 4), 2.0);
  EXPECT_LT(q.max_skew_deg, max_skew);
  EXPECT_LT(stretch_i_away_from_te(b, nw), 1.3);
  EXPECT_LT(q.max_area_ratio_i, 1.4);
  EXPECT_LT(q.max_area_ratio_j, 1.35);
  for (int level = 2; level <= levels; ++level) {
    Grid c = coarse_level(g, level);
    check_volumes(c);
    QualityReport qc = quality_report(c);
    EXPECT_LT(qc.max_skew_deg, max_skew) << "level " << level;
    EXPECT_LT(c_part_spacing_ratio(c.blocks[0], nw >> (level - 1), c.blocks[0].nj / 2), 4.0)
        << "level " << level;
  }
}

void expect_cgrid_conventions(const Grid& g, int na, int nw, int nj) {
  ASSERT_EQ(g.blocks.size(), 1u);
  const Block& b = g.blocks[0];
  EXPECT_EQ(b.ni, na + 2 * nw);
  EXPECT_EQ(b.nj, nj);
  validate_grid(g);
  check_volumes(g);
  // Wake cut nodes coincide exactly; i = 0 is the lower wake exit; the lower
  // surface comes first; the LE node is in the middle.
  for (int k = 0; k <= nw; ++k) {
    EXPECT_EQ(b.X(k, 0), b.X(b.ni - k, 0));
    EXPECT_EQ(b.Y(k, 0), b.Y(b.ni - k, 0));
  }
  EXPECT_GT(b.X(0, 0), 2.0);
  EXPECT_LT(b.Y(0, 1), b.Y(0, 0));
  EXPECT_GT(b.Y(b.ni, 1), b.Y(b.ni, 0));
  EXPECT_LT(b.Y(nw + na / 4, 0), b.Y(nw + 3 * na / 4, 0));
  EXPECT_NEAR(b.X(nw + na / 2, 0), 0.0, 1e-9);
  ASSERT_EQ(b.segments.size(), 6u);
  EXPECT_EQ(b.segments[1].type, BcType::Wall);
  EXPECT_EQ(b.segments[1].name, "airfoil");
}

}  // namespace

TEST(CGrid, YplusWallSpacingFromFlatPlateEstimate) {
  // Re = 6e6: C_f = (2 log10(6e6) - 0.65)^-2.3 = 12.906^-2.3 = 0.0027871,
  // h = 1 / (6e6 sqrt(0.0027871 / 2)) = 4.4646e-6.
  double cf = 0;
  double h = wall_spacing_for_yplus(1.0, 6e6, &cf);
  EXPECT_NEAR(cf, 0.0027871, 1e-7);
  EXPECT_NEAR(h, 4.4646e-6, 1e-9);
  EXPECT_NEAR(wall_spacing_for_yplus(2.0, 6e6), 2.0 * h, 1e-15);
  EXPECT_THROW(wall_spacing_for_yplus(1.0, 0.0), InputError);
}

TEST(CGrid, Naca0012Euler256x64MeetsQualityTargets) {
  AirfoilCurve af(naca4_contour("0012", true));
  CGridSpec s;  // defaults: 192 airfoil, 32 wake, 64 normal cells, far field 30
  s.levels = 4;
  CGridInfo info;
  Grid g = make_cgrid(af, s, &info);
  expect_cgrid_conventions(g, 192, 32, 64);
  QualityReport q = quality_report(g);
  EXPECT_GT(q.min_volume, 0.0);
  EXPECT_LT(q.wall_ortho_interior_max_deg, 1e-6);  // first layer along the wall normals
  EXPECT_LT(q.wall_ortho_max_deg, 5.0);            // TE nodes: half the wake/surface angle
  EXPECT_LT(q.max_stretch_i, 1.4);                 // 1.26 in the wake, up to 1.36 at the TE
  EXPECT_LT(q.max_stretch_j, 1.2);
  EXPECT_GE(q.far_field_min, 0.995 * 30.0);
  EXPECT_LT(q.far_field_max, 50.0);
  EXPECT_NEAR(q.first_cell_mean, info.wall_spacing, 0.05 * info.wall_spacing);
  EXPECT_LT(wake_orthogonality(g.blocks[0], 32), 1.0);
  check_multigrid_levels(g, 4);
  expect_smooth_cgrid(g, info, 32, 3, 40.0);
  EXPECT_LT(c_part_aspect_ratio(g.blocks[0], 32, 16), 12.0);  // 7; 139 marched (the band)
}

TEST(CGrid, MarchedGridHasTheBandThatSmoothingRemoves) {
  // The hyperbolic grid alone (smooth = false, the generator before the
  // redistribution): the lines of the TE region stay bunched all the way out.
  AirfoilCurve af(naca4_contour("0012", true));
  CGridSpec s;
  s.far_field = 40.0;
  s.smooth = false;
  CGridInfo info;
  Grid m = make_cgrid(af, s, &info);
  EXPECT_EQ(info.grid_method, "marched");
  QualityReport qm = quality_report(m);
  EXPECT_GT(qm.far_field_spacing_ratio, 30.0);  // 65
  EXPECT_GT(c_part_spacing_ratio(m.blocks[0], 32, 32), 10.0);
  s.smooth = true;
  Grid g = make_cgrid(af, s, &info);
  expect_smooth_cgrid(g, info, 32, 3, 40.0);
  QualityReport q = quality_report(g);
  // The wall layer is the marched one: same first cells, same orthogonality.
  EXPECT_EQ(q.first_cell_min, qm.first_cell_min);
  EXPECT_EQ(q.wall_ortho_max_deg, qm.wall_ortho_max_deg);
  for (int i = 0; i <= g.blocks[0].ni; ++i)
    for (int j = 0; j <= 1; ++j) {
      EXPECT_EQ(g.blocks[0].X(i, j), m.blocks[0].X(i, j));
      EXPECT_EQ(g.blocks[0].Y(i, j), m.blocks[0].Y(i, j));
    }
  // The outer boundary: half circle of radius 40 + 0.5 about the mid-chord,
  // flat behind; the far-field distance stays at least far_field.
  EXPECT_GE(q.far_field_min, 40.0 - 1e-9);
  EXPECT_NEAR(g.blocks[0].X(128, 64), 0.5 - 40.5, 1e-9);
  EXPECT_NEAR(g.blocks[0].Y(256, 64), 40.5, 1e-9);
  EXPECT_NEAR(g.blocks[0].X(224, 64), 1.0, 1e-9);  // the TE column ends above the TE
}

TEST(CGrid, Naca64A010Euler288x64) {
  AirfoilCurve af(naca64a_contour("64A010"));
  CGridSpec s;
  s.cells_airfoil = 224;
  s.cells_wake = 32;
  s.levels = 5;
  CGridInfo info;
  Grid g = make_cgrid(af, s, &info);
  expect_cgrid_conventions(g, 224, 32, 64);
  QualityReport q = quality_report(g);
  EXPECT_LT(q.wall_ortho_interior_max_deg, 1e-6);
  EXPECT_LT(q.wall_ortho_max_deg, 4.0);
  EXPECT_LT(q.max_stretch_i, 1.4);
  EXPECT_LT(q.max_stretch_j, 1.2);
  EXPECT_GE(q.far_field_min, 0.995 * 30.0);
  EXPECT_LT(wake_orthogonality(g.blocks[0], 32), 1.0);
  expect_smooth_cgrid(g, info, 32, 3, 40.0);
  EXPECT_LT(c_part_aspect_ratio(g.blocks[0], 32, 16), 12.0);
}

TEST(CGrid, Rae2822FromCoordinateFile368x64) {
  AirfoilContour c =
      read_airfoil_file(std::string(OSPREY_SOURCE_DIR) + "/inputs/airfoils/RAE2822.dat");
  AirfoilCurve af(c);
  CGridSpec s;
  s.cells_airfoil = 288;
  s.cells_wake = 40;
  s.levels = 4;
  CGridInfo info;
  Grid g = make_cgrid(af, s, &info);
  expect_cgrid_conventions(g, 288, 40, 64);
  QualityReport q = quality_report(g);
  EXPECT_LT(q.wall_ortho_interior_max_deg, 1e-6);
  EXPECT_LT(q.wall_ortho_max_deg, 4.0);
  EXPECT_LT(q.max_stretch_i, 1.4);
  EXPECT_LT(q.max_stretch_j, 1.2);
  expect_smooth_cgrid(g, info, 40, 3, 40.0);
  EXPECT_LT(c_part_aspect_ratio(g.blocks[0], 40, 16), 16.0);
  // The bisector wake of the aft-cambered section leaves downward and turns to +x.
  const Block& b = g.blocks[0];
  EXPECT_LT(b.Y(39, 0), 0.0);
  EXPECT_NEAR(b.Y(1, 0) - b.Y(0, 0), 0.0, 1e-6);
}

TEST(CGrid, Rans512x128YplusOneFarField100) {
  AirfoilCurve af(tmr0012_contour());
  CGridSpec s;
  s.cells_airfoil = 384;
  s.cells_wake = 64;
  s.cells_normal = 128;
  s.y_plus = 1.0;
  s.reynolds = 6e6;
  s.far_field = 100.0;
  s.levels = 5;
  CGridInfo info;
  // (Generation time is a benchmark matter, not a test: `osprey grid` prints it.)
  Grid g = make_cgrid(af, s, &info);
  expect_cgrid_conventions(g, 384, 64, 128);
  QualityReport q = quality_report(g);
  EXPECT_NEAR(info.wall_spacing, 4.4646e-6, 1e-9);
  // Area / face length: the TE cells are a little lower (their TE edge follows the bisector).
  EXPECT_NEAR(q.first_cell_min, info.wall_spacing, 5e-3 * info.wall_spacing);
  EXPECT_NEAR(q.first_cell_max, info.wall_spacing, 5e-3 * info.wall_spacing);
  EXPECT_LT(q.wall_ortho_interior_max_deg, 1e-6);
  EXPECT_LT(q.max_stretch_i, 1.25);
  EXPECT_LT(q.max_stretch_j, 1.2);
  EXPECT_GE(q.far_field_min, 0.995 * 100.0);
  EXPECT_LT(wake_orthogonality(g.blocks[0], 64), 0.5);
  expect_smooth_cgrid(g, info, 64, 3, 45.0);
  // The boundary layer keeps the marched wall-normal lines: cells of the first
  // nj/4 layers (up to 0.002 chords) over the airfoil are nearly orthogonal.
  const Block& b = g.blocks[0];
  Block inner = b;
  inner.resize(b.ni - 2 * 64, 32);
  for (int j = 0; j <= 32; ++j)
    for (int i = 0; i <= inner.ni; ++i)
      inner.X(i, j) = b.X(i + 64, j), inner.Y(i, j) = b.Y(i + 64, j);
  inner.segments.assign(1, b.segments[1]);  // the wall, so the TE corner cells are left out
  inner.segments[0].begin = 0;
  inner.segments[0].end = inner.ni;
  Grid gi;
  gi.blocks.push_back(inner);
  EXPECT_LT(quality_report(gi).max_skew_deg, 5.0);
  EXPECT_LT(c_part_aspect_ratio(b, 64, 96), 20.0);  // 15; 540 marched
}

TEST(CGrid, HalvingCheckNamesTheCounts) {
  AirfoilCurve af(naca4_contour("0012", true));
  CGridSpec s;
  s.cells_wake = 30;
  s.levels = 3;
  try {
    make_cgrid(af, s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("cells_wake = 30"), std::string::npos) << m;
    EXPECT_NE(m.find("2^(levels-1) = 4"), std::string::npos) << m;
  }
  s.cells_wake = 32;
  s.cells_normal = 62;
  try {
    check_cgrid_counts(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nj (cells_normal) = 62"), std::string::npos) << e.what();
  }
  s.cells_normal = 64;
  s.cells_airfoil = 191;
  EXPECT_THROW(check_cgrid_counts(s), InputError);  // odd airfoil count
  s.cells_airfoil = 192;
  s.levels = 6;  // 2^5 = 32 divides ni = 256, nj = 64, 32 wake and 192 airfoil cells
  EXPECT_NO_THROW(check_cgrid_counts(s));
  s.levels = 7;  // 64 does not divide the 32 wake cells
  EXPECT_THROW(check_cgrid_counts(s), InputError);
}

TEST(CGrid, BluntTrailingEdgeIsRefusedUnlessClosed) {
  AirfoilContour open = naca4_contour("0012", false);
  EXPECT_NEAR(open.te_gap(), 0.00252, 1e-12);
  CGridSpec s;
  s.cells_airfoil = 96;
  s.cells_wake = 16;
  s.cells_normal = 32;
  EXPECT_THROW(make_cgrid(AirfoilCurve(open), s), InputError);
  Grid g = make_cgrid(AirfoilCurve(close_trailing_edge(open)), s);
  check_volumes(g);
}

TEST(CGrid, CamberedAndThickSectionsAndCoarseGrids) {
  CGridSpec s;
  for (const char* d : {"2412", "4415", "0018", "0006", "6409"}) {
    CGridInfo info;
    Grid g = make_cgrid(AirfoilCurve(naca4_contour(d, true)), s, &info);
    EXPECT_EQ(info.grid_method, "smoothed") << d << ": " << info.smoothing_note;
    QualityReport q = quality_report(g);
    EXPECT_GT(q.min_volume, 0.0) << d;
    EXPECT_LT(q.wall_ortho_interior_max_deg, 1e-6) << d;
    EXPECT_LT(q.max_skew_deg, 45.0) << d;
    EXPECT_LT(q.far_field_spacing_ratio, 1.05) << d;
  }
  s.cells_airfoil = 48;
  s.cells_wake = 8;
  s.cells_normal = 16;
  Grid g = make_cgrid(AirfoilCurve(naca4_contour("0012", true)), s);
  check_volumes(g);
}

TEST(Quality, NegativeVolumeNamesBlockAndCell) {
  CGridSpec s;
  s.cells_airfoil = 48;
  s.cells_wake = 8;
  s.cells_normal = 8;
  Grid g = make_cgrid(AirfoilCurve(naca4_contour("0012", true)), s);
  Block& b = g.blocks[0];
  for (int i = 0; i <= b.ni; ++i) {  // swap node rows 3 and 4: every cell of row 3 folds
    std::swap(b.X(i, 3), b.X(i, 4));
    std::swap(b.Y(i, 3), b.Y(i, 4));
  }
  try {
    quality_report(g);
    FAIL() << "no error";
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("block 0"), std::string::npos) << m;
    EXPECT_NE(m.find("cell (0, 3)"), std::string::npos) << m;
    EXPECT_NE(m.find("negative volume"), std::string::npos) << m;
  }
}

TEST(Quality, SkewAreaRatioAspectAndFarFieldSpacingDefinitions) {
  // Parallelogram cells with 60-degree corners: skew 30 degrees; the cell at
  // the wall segment's end node (here the corner (0, 0) moved) is left out.
  Grid g;
  g.blocks.resize(1);
  Block& b = g.blocks[0];
  b.resize(4, 4);
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) b.X(i, j) = i + j / std::sqrt(3.0), b.Y(i, j) = j;
  b.X(0, 0) -= 0.3;
  BoundarySegment w;
  w.side = Side::JMin;
  w.begin = 0;
  w.end = 4;
  w.type = BcType::Wall;
  b.segments = {w};
  QualityReport q = quality_report(g);
  EXPECT_NEAR(q.max_skew_deg, 30.0, 1e-9);
  EXPECT_FALSE(q.max_skew_at.i == 0 && q.max_skew_at.j == 0);
  // Cell widths 1, 1.5, 2.25, 3.375 and height 1: area ratio 1.5 in i, 1 in j;
  // aspect ratio for j >= nj/4 = 1 is 3.375; far-field spacing along JMax
  // 3.375 in all, 1.5 over the cells opposite the wall [1, 3).
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) b.X(i, j) = (std::pow(1.5, i) - 1.0) / 0.5, b.Y(i, j) = j;
  b.segments[0].begin = 1;
  b.segments[0].end = 3;
  BoundarySegment f;
  f.side = Side::JMax;
  f.begin = 0;
  f.end = 4;
  f.type = BcType::FarField;
  b.segments.push_back(f);
  q = quality_report(g);
  EXPECT_NEAR(q.max_skew_deg, 0.0, 1e-9);
  EXPECT_NEAR(q.max_area_ratio_i, 1.5, 1e-12);
  EXPECT_NEAR(q.max_area_ratio_j, 1.0, 1e-12);
  EXPECT_NEAR(q.max_aspect_ratio_outer, 3.375, 1e-12);
  EXPECT_EQ(q.max_aspect_outer_at.i, 3);
  EXPECT_NEAR(q.far_field_spacing_ratio_all, 3.375, 1e-12);
  EXPECT_NEAR(q.far_field_spacing_ratio, 1.5, 1e-12);
  EXPECT_NEAR(q.far_field_spacing_max_adjacent, 1.5, 1e-12);
}

TEST(CGrid, SmoothingFallsBackAndSaysWhy) {
  // Eight normal cells over 30 chords (growth 2.3 per cell): the smoothing of
  // such coarse layers folds a cell; the redistributed grid is kept instead
  // and the note names the cell. Whatever stage is kept, every volume is
  // positive and a dropped stage is reported.
  CGridSpec s;
  s.cells_airfoil = 48;
  s.cells_wake = 8;
  s.cells_normal = 8;
  CGridInfo info;
  Grid g = make_cgrid(AirfoilCurve(naca4_contour("0012", true)), s, &info);
  check_volumes(g);
  EXPECT_NE(info.grid_method, "marched");
  if (info.grid_method != "smoothed") {
    EXPECT_NE(info.smoothing_note.find("the blended grid is kept"), std::string::npos)
        << info.smoothing_note;
  }
}
