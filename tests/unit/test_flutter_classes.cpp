// The flutter-boundary class rows (driver/flutter_classes.hpp, issue 27) on a
// made-up sweep with the seed's sequence at M 0.875, fully turbulent (chapter
// 8): stable about the original equilibrium, bifurcated onto a new one from
// V_F 1.4, a limit cycle about it from 2.2, a single equilibrium again above
// 2.4. boundary.csv keeps flutter_points.csv's columns first and adds a row at
// each change of equilibrium or kind of motion, bracketed by its samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "driver/flutter_classes.hpp"

using namespace osprey;
using structure::FlutterSearchResult;
using structure::StabilitySample;

namespace {

StabilitySample sample(double vf, const std::string& cls, double g) {
  StabilitySample s;
  s.mach = 0.875;
  s.vf = vf;
  s.motion_class = cls;
  s.growth_rate = g;
  s.valid = cls != "undetermined";
  s.source = "response";
  return s;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) v.push_back(l);
  return v;
}

FlutterSearchResult seed_like() {
  FlutterSearchResult r;
  r.mach = 0.875;
  // Out of V_F order, as sweeps and refinements come; a superseded run and an
  // undetermined one must not split a range.
  r.samples = {sample(1.0, "stable_about_original", -0.02),
               sample(1.6, "stable_about_new", -0.01),
               sample(2.0, "stable_about_new", -0.005),
               sample(2.3, "lco_about_new", 0.01),
               sample(2.6, "stable_about_original", -0.01),
               sample(1.2, "stable_about_original", -0.02),
               sample(1.8, "undetermined", 0.0),
               sample(2.6, "unstable_about_new", 0.1)};
  r.samples[7].superseded = true;
  r.samples[7].vf = 2.5;
  return r;
}

}  // namespace

TEST(FlutterClasses, SeedSequenceGivesItsRanges) {
  const FlutterSearchResult r = seed_like();
  const auto ranges = driver::class_ranges(r);
  ASSERT_EQ(ranges.size(), 4u);
  EXPECT_EQ(ranges[0].motion_class, "stable_about_original");
  EXPECT_DOUBLE_EQ(ranges[0].vf_from, 1.0);
  EXPECT_DOUBLE_EQ(ranges[0].vf_to, 1.2);
  EXPECT_EQ(ranges[0].samples, 2);
  EXPECT_EQ(ranges[1].motion_class, "stable_about_new");
  EXPECT_DOUBLE_EQ(ranges[1].vf_from, 1.6);
  EXPECT_DOUBLE_EQ(ranges[1].vf_to, 2.0);  // the undetermined 1.8 leaves it whole
  EXPECT_EQ(ranges[2].motion_class, "lco_about_new");
  EXPECT_EQ(ranges[3].motion_class, "stable_about_original");
  EXPECT_DOUBLE_EQ(ranges[3].vf_from, 2.6);

  const auto changes = driver::class_changes(r);
  ASSERT_EQ(changes.size(), 3u);
  EXPECT_TRUE(changes[0].equilibrium);  // bifurcation between 1.2 and 1.6
  EXPECT_DOUBLE_EQ(changes[0].vf_lo, 1.2);
  EXPECT_DOUBLE_EQ(changes[0].vf_hi, 1.6);
  EXPECT_FALSE(changes[1].equilibrium);  // onto the limit cycle, same equilibrium
  EXPECT_EQ(changes[1].below, "stable_about_new");
  EXPECT_EQ(changes[1].above, "lco_about_new");
  EXPECT_TRUE(changes[2].equilibrium);  // back to the original equilibrium
  EXPECT_DOUBLE_EQ(changes[2].vf_lo, 2.3);
  EXPECT_DOUBLE_EQ(changes[2].vf_hi, 2.6);
}

TEST(FlutterClasses, BoundaryCsvKeepsThePointColumnsFirst) {
  FlutterSearchResult r = seed_like();
  structure::FlutterPoint p;
  p.mach = 0.875;
  p.vf = 0.447;
  p.frequency_ratio = 0.9;
  p.kappa = 0.2;
  p.vf_lo = 0.44;
  p.vf_hi = 0.45;
  p.iterations = 5;
  r.samples.push_back(sample(0.44, "stable_about_original", -0.001));
  r.samples.push_back(sample(0.45, "unstable_about_original", 0.001));
  r.samples.push_back(sample(0.8, "stable_about_original", -0.01));
  r.points = {p};
  const auto l = lines(driver::boundary_csv({r}));
  ASSERT_EQ(l.size(), 5u);
  EXPECT_EQ(l[0],
            "mach,vf,frequency_ratio,kappa,kind,vf_lo,vf_hi,iterations,class_below,class_above");
  // The flutter point's row: flutter_points.csv's eight values, then the classes.
  EXPECT_EQ(l[1],
            "0.875,0.447,0.9,0.2,onset,0.44,0.45,5,stable_about_original,unstable_about_original");
  // The stable -> unstable change between 0.45 and 0.8 is that flutter point's
  // recovery side and not a row; the three others are, in V_F order.
  EXPECT_EQ(
      l[2],
      "0.875,1.4,nan,nan,equilibrium_change,1.2,1.6,0,stable_about_original,stable_about_new");
  EXPECT_EQ(l[3], "0.875,2.15,nan,nan,class_change,2,2.3,0,stable_about_new,lco_about_new");
  EXPECT_EQ(l[4],
            "0.875,2.45,nan,nan,equilibrium_change,2.3,2.6,0,lco_about_new,stable_about_original");
}

TEST(FlutterClasses, SweepColumnsMatchTheirHeader) {
  std::ostringstream os;
  StabilitySample s = sample(2.3, "lco_about_new", 0.01);
  s.lco = true;
  s.new_equilibrium = true;
  s.mean_h_over_b = 0.02786;
  s.lco_h_over_b = 0.01;
  driver::write_sweep_class_columns(os, s);
  const std::string h = driver::sweep_class_header(), v = os.str();
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), std::count(v.begin(), v.end(), ','));
  EXPECT_EQ(v.rfind(",lco_about_new,1,0.02786,", 0), 0u) << v;
}
