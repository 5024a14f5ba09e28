// The `osprey ibl` surface CSV (issue 21): the row order it must have (from one
// trailing edge around the leading edge to the other: x falls to its smallest
// value and then rises, as in an XFOIL DUMP; either direction), refused with the
// file, the line and the reason otherwise (a row out of order, a repeated point,
// a non-finite value, too few rows on a surface); C_p above the isentropic
// stagnation value clipped and reported within a tolerance, refused beyond it.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "synthetic_airfoil.hpp"
#include "transition/surface_csv.hpp"
#include "xfoil_data.hpp"

namespace tr = osprey::transition;
namespace tt = osprey::transition::testing;
namespace fs = std::filesystem;

namespace {

struct Rows {
  std::vector<double> x, y, v;
};

Rows rows_of(const tr::WallSurface& w) {
  return {w.x, w.y, w.ue};
}

std::string csv_text(const Rows& r, const std::string& column = "ue") {
  std::string s = "x,y," + column + "\n";
  char b[128];
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    std::snprintf(b, sizeof b, "%.17g,%.17g,%.17g\n", r.x[i], r.y[i], r.v[i]);
    s += b;
  }
  return s;
}

// The file `name` in a scratch folder with `text`; its path.
std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("osprey_surface_csv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const osprey::InputError& e) {
    return e.what();
  }
  return "";
}

// 50 rows per surface: data row k (from 0) is on file line k + 2; rows 0-49
// upper (trailing edge to leading edge), 50-99 lower; rows 49 and 50 share the
// smallest x (the leading edge lies between two rows).
Rows airfoil() {
  return rows_of(tt::synthetic_airfoil(50).wall);
}

void swap_rows(Rows& r, std::size_t i, std::size_t j) {
  std::swap(r.x[i], r.x[j]);
  std::swap(r.y[i], r.y[j]);
  std::swap(r.v[i], r.v[j]);
}

}  // namespace

TEST(SurfaceCsvOrder, AcceptsTheDumpOrderAndItsReverse) {
  const Rows fwd = airfoil();
  Rows rev = fwd;
  for (std::size_t i = 0; i < fwd.x.size(); ++i) {
    rev.x[i] = fwd.x[fwd.x.size() - 1 - i];
    rev.y[i] = fwd.y[fwd.x.size() - 1 - i];
    rev.v[i] = fwd.v[fwd.x.size() - 1 - i];
  }
  const tr::SurfaceTable a = tr::read_surface_csv(write_file("fwd.csv", csv_text(fwd)));
  const tr::SurfaceTable b = tr::read_surface_csv(write_file("rev.csv", csv_text(rev)));
  ASSERT_EQ(a.x.size(), 100u);
  ASSERT_EQ(b.x.size(), 100u);
  ASSERT_EQ(a.line.size(), 100u);
  EXPECT_EQ(a.line.front(), 2);
  EXPECT_EQ(a.line.back(), 101);
  // The orientation (counter-clockwise: upper first) decides which part is the
  // upper surface, so both orders give the same surfaces.
  tr::FreeStream f;
  f.mach = 0.3;
  f.reynolds = 3e6;
  const tr::TransitionResult ra = tr::predict_transition(tr::wall_surface_from_table(a, f), {});
  const tr::TransitionResult rb = tr::predict_transition(tr::wall_surface_from_table(b, f), {});
  EXPECT_NEAR(ra.upper.x_tr, rb.upper.x_tr, 1e-9);
  EXPECT_NEAR(ra.lower.x_tr, rb.lower.x_tr, 1e-9);
  // A closed contour (a sharp trailing edge: the last row repeats the first) is fine.
  Rows closed = fwd;
  closed.x.push_back(fwd.x[0]);
  closed.y.push_back(fwd.y[0]);
  closed.v.push_back(-fwd.v[0]);
  EXPECT_EQ(tr::read_surface_csv(write_file("closed.csv", csv_text(closed))).x.size(), 101u);
}

TEST(SurfaceCsvOrder, ARowOutOfOrderIsRefusedWithItsLine) {
  // Two rows of the lower surface swapped: x falls on line 73 (row 71).
  Rows r = airfoil();
  swap_rows(r, 70, 71);
  const std::string p = write_file("swap_lower.csv", csv_text(r));
  std::string m = error_of([&] { tr::read_surface_csv(p); });
  EXPECT_EQ(m.find(p + ":73: x = "), 0u) << m;
  EXPECT_NE(m.find("after the leading edge (smallest x, line 51)"), std::string::npos) << m;
  EXPECT_NE(m.find("than x = "), std::string::npos) << m;
  EXPECT_NE(m.find("on line 72"), std::string::npos) << m;
  // Two rows of the upper surface swapped: x rises on line 13 (row 11).
  r = airfoil();
  swap_rows(r, 10, 11);
  const std::string q = write_file("swap_upper.csv", csv_text(r));
  m = error_of([&] { tr::read_surface_csv(q); });
  EXPECT_EQ(m.find(q + ":13: x = "), 0u) << m;
  EXPECT_NE(m.find("before the leading edge (smallest x, line 51)"), std::string::npos) << m;
  // Comment and blank lines count: the line is the file's.
  r = airfoil();
  swap_rows(r, 70, 71);
  std::string text = csv_text(r);
  text.insert(text.find('\n') + 1, "# a comment\n\n");
  m = error_of([&] { tr::read_surface_csv(write_file("comment.csv", text)); });
  EXPECT_NE(m.find(":75: x = "), std::string::npos) << m;
  // Shuffled rows (a fixed permutation).
  r = airfoil();
  for (std::size_t i = 0; i < r.x.size(); i += 7) swap_rows(r, i, (i * 37 + 11) % r.x.size());
  m = error_of([&] { tr::read_surface_csv(write_file("shuffled.csv", csv_text(r))); });
  EXPECT_NE(m.find("shuffled.csv:"), std::string::npos) << m;
  EXPECT_NE(m.find("leading edge (smallest x, line "), std::string::npos) << m;
  // Each surface from its leading edge to its trailing edge (Lednicer's
  // order): x falls back at the start of the second surface, line 52.
  const Rows a = airfoil();
  Rows led;
  for (int k = 49; k >= 0; --k)
    led.x.push_back(a.x[k]), led.y.push_back(a.y[k]), led.v.push_back(1);
  for (int k = 50; k < 100; ++k)
    led.x.push_back(a.x[k]), led.y.push_back(a.y[k]), led.v.push_back(1);
  m = error_of([&] { tr::read_surface_csv(write_file("lednicer.csv", csv_text(led))); });
  EXPECT_NE(m.find("lednicer.csv:52: x = "), std::string::npos) << m;
  EXPECT_NE(m.find("after the leading edge"), std::string::npos) << m;
}

TEST(SurfaceCsvOrder, ARepeatedPointIsRefused) {
  Rows r = airfoil();
  r.x.insert(r.x.begin() + 31, r.x[30]);
  r.y.insert(r.y.begin() + 31, r.y[30]);
  r.v.insert(r.v.begin() + 31, r.v[30]);
  const std::string m =
      error_of([&] { tr::read_surface_csv(write_file("repeat.csv", csv_text(r))); });
  EXPECT_NE(m.find("repeat.csv:33: the point (x, y) of line 32 repeated"), std::string::npos) << m;
}

TEST(SurfaceCsvOrder, NonFiniteValuesAreRefused) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999"}) {
    std::string text = csv_text(airfoil());
    // Line 12 (row 10): its x.
    std::size_t pos = 0;
    for (int k = 0; k < 11; ++k) pos = text.find('\n', pos) + 1;
    text.replace(pos, text.find(',', pos) - pos, bad);
    const std::string m = error_of([&] { tr::read_surface_csv(write_file("nan.csv", text)); });
    EXPECT_NE(m.find("nan.csv:12: column 1 ('x'): cannot read '" + std::string(bad) +
                     "' as a finite number"),
              std::string::npos)
        << m;
  }
}

TEST(SurfaceCsvOrder, TooFewRowsOnASurfaceAreRefused) {
  const Rows a = airfoil();
  Rows r;  // rows 47-99: two rows before the leading edge (row 49, now line 4)
  for (std::size_t k = 47; k < a.x.size(); ++k)
    r.x.push_back(a.x[k]), r.y.push_back(a.y[k]), r.v.push_back(a.v[k]);
  std::string m = error_of([&] { tr::read_surface_csv(write_file("few.csv", csv_text(r))); });
  EXPECT_NE(m.find("few.csv: only 2 rows before the leading edge (smallest x, line 4)"),
            std::string::npos)
      << m;
  // Sorted by x: the first row is the leading edge.
  r = Rows();
  for (std::size_t k = 50; k < a.x.size(); ++k)
    r.x.push_back(a.x[k]), r.y.push_back(a.y[k]), r.v.push_back(a.v[k]);
  m = error_of([&] { tr::read_surface_csv(write_file("sorted.csv", csv_text(r))); });
  EXPECT_NE(m.find("sorted.csv: only 0 rows before the leading edge (smallest x, line 2)"),
            std::string::npos)
      << m;
}

TEST(SurfaceCsvCp, StagnationValue) {
  tr::FreeStream f;
  f.mach = 0.0;
  EXPECT_EQ(tr::stagnation_cp(f), 1.0);
  // 2/(gamma M^2) [(1 + 0.2 M^2)^3.5 - 1].
  f.mach = 0.16;
  EXPECT_NEAR(tr::stagnation_cp(f), 1.0064163944804019, 1e-14);
  f.mach = 0.8;
  EXPECT_NEAR(tr::stagnation_cp(f), 1.1704018070505529, 1e-14);
  f.mach = 1e-4;  // the M^2/4 limit, without cancellation
  EXPECT_NEAR(tr::stagnation_cp(f), 1.0 + 0.25e-8, 1e-15);
  // At the stagnation value the speed is zero.
  f.mach = 0.5;
  f.reynolds = 1e6;
  EXPECT_NEAR(tr::edge_speed_from_cp(tr::stagnation_cp(f), f), 0.0, 1e-7);
}

// Rule: cp0 < C_p <= cp0 + 1e-3 is clipped to cp0 (U_e = 0) and counted with
// the largest excess and its line; a larger excess is refused naming the line.
TEST(SurfaceCsvCp, AboveTheStagnationValueClippedWithinTheToleranceRefusedBeyond) {
  tr::FreeStream f;
  f.mach = 0.3;
  f.reynolds = 3e6;
  const double cp0 = tr::stagnation_cp(f);
  Rows r = airfoil();
  for (double& v : r.v) v = 1.0 - v * v;  // any C_p below cp0
  r.v[48] = cp0 + 2e-4;                   // line 50
  r.v[51] = cp0 + 7e-4;                   // line 53
  r.v[52] = cp0;                          // exactly the stagnation value: not clipped
  const tr::SurfaceTable t = tr::read_surface_csv(write_file("cp.csv", csv_text(r, "cp")));
  tr::CpClipping c;
  const tr::WallSurface w = tr::wall_surface_from_table(t, f, &c);
  EXPECT_EQ(c.clipped, 2);
  EXPECT_NEAR(c.max_excess, 7e-4, 1e-15);
  EXPECT_EQ(c.max_excess_line, 53);
  EXPECT_EQ(c.cp0, cp0);
  EXPECT_EQ(c.tolerance, 1e-3);
  EXPECT_EQ(w.ue[48], 0.0);
  EXPECT_EQ(w.ue[51], 0.0);
  EXPECT_NEAR(w.ue[52], 0.0, 1e-7);
  EXPECT_EQ(w.ue[10], tr::edge_speed_from_cp(r.v[10], f));
  // Nothing above: nothing clipped.
  r.v[48] = r.v[51] = 0.5;
  tr::CpClipping none;
  tr::wall_surface_from_table(tr::read_surface_csv(write_file("cp0.csv", csv_text(r, "cp"))), f,
                              &none);
  EXPECT_EQ(none.clipped, 0);
  EXPECT_EQ(none.max_excess_line, 0);
  // Beyond the tolerance: refused, with the line and the values.
  r.v[60] = cp0 + 1.5e-3;  // line 62
  const std::string p = write_file("cp_bad.csv", csv_text(r, "cp"));
  const std::string m =
      error_of([&] { tr::wall_surface_from_table(tr::read_surface_csv(p), f, nullptr); });
  EXPECT_EQ(m.find(p + ":62: cp "), 0u) << m;
  EXPECT_NE(m.find("above the stagnation value C_p0 = 1.02270295"), std::string::npos) << m;
  EXPECT_NE(m.find("(isentropic, M 0.3, gamma 1.4) by 0.0015"), std::string::npos) << m;
  EXPECT_NE(m.find("tolerance 0.001"), std::string::npos) << m;
  // ue input is used as given: no such check.
  EXPECT_EQ(tr::wall_surface_from_table(tr::read_surface_csv(write_file("ue.csv", csv_text(r))), f)
                .ue[60],
            r.v[60]);
}

// A C_p clipped at the stagnation value gives that row U_e = 0 exactly: the
// stagnation point is put on it (split_surface), so the march starts as from
// any stagnation point. XFOIL's DUMP at N_crit 9, alpha 0, 2, 4 as C_p (the
// isentropic C_p of |U_e|, the row nearest the stagnation point 5e-5 above
// C_p0, as XFOIL's own CPWR is at alpha 4): the transition points of the |U_e|
// input (a vertex beside the zero-speed row used to start the march at
// xi -> 0 and report laminar separation at x/c 0.002 on the upper surface at
// alpha 4).
TEST(SurfaceCsvCp, AClippedRowIsTheStagnationPoint) {
  namespace tx = osprey::transition::testing;
  tr::FreeStream f;
  f.mach = 0.16;
  f.reynolds = 2.88e6;
  const double cp0 = tr::stagnation_cp(f);
  for (const double alpha : {0.0, 2.0, 4.0}) {
    const tr::WallSurface d =
        tx::read_dump(tx::case_path(tx::xfoil_data_dir(), 9, alpha, "bl"), 0.16, 2.88e6);
    Rows mag{d.x, d.y, d.ue}, cp{d.x, d.y, d.ue};
    std::size_t k = 0;
    for (std::size_t i = 0; i < d.ue.size(); ++i) {
      mag.v[i] = std::abs(d.ue[i]);
      const double u2 = d.ue[i] * d.ue[i];
      cp.v[i] = (std::pow(1.0 + 0.2 * 0.0256 * (1.0 - u2), 3.5) - 1.0) / (0.7 * 0.0256);
      if (std::abs(d.ue[i]) < std::abs(d.ue[k])) k = i;
    }
    cp.v[k] = cp0 + 5e-5;
    tr::CpClipping c;
    const tr::WallSurface wc = tr::wall_surface_from_table(
        tr::read_surface_csv(write_file("dump_cp.csv", csv_text(cp, "cp"))), f, &c);
    const tr::WallSurface wm = tr::wall_surface_from_table(
        tr::read_surface_csv(write_file("dump_mag.csv", csv_text(mag))), f);
    EXPECT_EQ(c.clipped, 1);
    EXPECT_EQ(wc.ue[k], 0.0);
    const tr::SurfaceSplit sp = tr::split_surface(wc);
    ASSERT_EQ(sp.at_stagnation.size(), 1u);
    EXPECT_EQ(sp.at_stagnation[0], static_cast<int>(k));
    const tr::TransitionResult rc = tr::predict_transition(wc, {});
    const tr::TransitionResult rm = tr::predict_transition(wm, {});
    std::printf("alpha %.0f: x_tr upper %.5f / %.5f, lower %.5f / %.5f (cp / |ue| input)\n", alpha,
                rc.upper.x_tr, rm.upper.x_tr, rc.lower.x_tr, rm.lower.x_tr);
    EXPECT_EQ(rc.upper.kind, tr::TransitionKind::Free);
    EXPECT_EQ(rc.lower.kind, tr::TransitionKind::Free);
    EXPECT_NEAR(rc.upper.x_tr, rm.upper.x_tr, 2e-3);
    EXPECT_NEAR(rc.lower.x_tr, rm.lower.x_tr, 2e-3);
  }
}
