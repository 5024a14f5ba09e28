// Surface extraction and stagnation point (see surface.hpp).
#include "transition/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace osprey::transition {
namespace {

[[noreturn]] void fail(const std::string& why) {
  throw InputError("wall surface: " + why);
}

// Smallest |U_e|/U_inf handed to the boundary layer: keeps log(U_e) finite
// where noisy pressures exceed the stagnation value.
constexpr double kUeFloor = 1e-6;

}  // namespace

double body_x_c(const BodyFrame& f, double x, double y) {
  const double c = std::cos(f.angle), s = std::sin(f.angle);
  return ((x - f.x_le) * c + (y - f.y_le) * s) / f.chord;
}

SurfaceSplit split_surface(const WallSurface& w) {
  const std::size_t n = w.x.size();
  if (w.y.size() != n)
    fail("x has " + std::to_string(n) + " values but y has " + std::to_string(w.y.size()));
  const bool use_p = !w.p_w.empty();
  if (use_p == !w.ue.empty()) fail("give exactly one of wall pressure and edge speed");
  const std::vector<double>& v = use_p ? w.p_w : w.ue;
  if (v.size() != n) {
    fail(std::string(use_p ? "p_w" : "ue") + " has " + std::to_string(v.size()) + " values for " +
         std::to_string(n) + " faces");
  }
  if (n < static_cast<std::size_t>(2 * kMinFacesPerSide)) {
    fail("too few faces (" + std::to_string(n) + "); at least " +
         std::to_string(2 * kMinFacesPerSide) + " are needed, " + std::to_string(kMinFacesPerSide) +
         " on each side of the stagnation point");
  }
  if (!(w.frame.chord > 0.0) || !std::isfinite(w.frame.chord)) fail("chord must be > 0");
  validate(w.free_stream);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(w.x[i]) || !std::isfinite(w.y[i]) || !std::isfinite(v[i])) {
      fail("face " + std::to_string(i) + " has a non-finite value");
    }
  }

  SurfaceSplit out;
  out.s.assign(n, 0.0);
  out.x_c.resize(n);
  out.ue.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) out.s[i] = out.s[i - 1] + std::hypot(w.x[i] - w.x[i - 1], w.y[i] - w.y[i - 1]);
    out.x_c[i] = body_x_c(w.frame, w.x[i], w.y[i]);
  }
  const double length = out.s[n - 1];
  for (std::size_t i = 1; i < n; ++i) {
    if (!(out.s[i] - out.s[i - 1] > 1e-12 * length)) {
      fail("faces " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
    }
  }
  std::vector<double> u(n);
  bool signed_input = false;
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = use_p ? edge_speed_from_pressure(v[i], w.free_stream) : v[i];
    if (u[i] < 0.0) signed_input = true;
  }

  StagnationPoint& st = out.stagnation;
  st.signed_input = signed_input;
  // The leading edge: the face with the smallest body-frame x/c.
  const int i_le =
      static_cast<int>(std::min_element(out.x_c.begin(), out.x_c.end()) - out.x_c.begin());
  if (signed_input) {
    // Sign change of the tangential speed, interpolated linearly (as XFOIL
    // does); among several (noise), the one nearest the leading edge.
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if ((u[i] > 0.0) != (u[i + 1] > 0.0)) {
        const double d = std::abs(0.5 * (out.s[i] + out.s[i + 1]) - out.s[i_le]);
        if (d < best_d) {
          best_d = d;
          best = static_cast<int>(i);
        }
      }
    }
    if (best < 0) fail("signed edge speed never changes sign");
    const double f = u[best] / (u[best] - u[best + 1]);
    st.before = best;
    st.s = out.s[best] + f * (out.s[best + 1] - out.s[best]);
  } else {
    // |U_e| ~ |s - s0| near a stagnation point, so U_e^2 is a parabola with
    // its vertex at s0: fit it through the smallest |U_e| and its neighbours.
    // The search is limited to the front half of the chord, where a
    // stagnation point can be, so that low speeds elsewhere do not mislead it.
    int im = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (out.x_c[i] - out.x_c[i_le] > 0.5) continue;
      if (im < 0 || u[i] < u[im]) im = static_cast<int>(i);
    }
    if (im <= 0 || im >= static_cast<int>(n) - 1) {
      fail("the stagnation point (smallest edge speed) is at face " + std::to_string(im) +
           ", the end of the array; faces must run from one trailing edge around the leading edge "
           "to the other");
    }
    const double s0 = out.s[im - 1], s1 = out.s[im], s2 = out.s[im + 1];
    const double q0 = u[im - 1] * u[im - 1], q1 = u[im] * u[im], q2 = u[im + 1] * u[im + 1];
    // Divided differences of the interpolating parabola q(s).
    const double d01 = (q1 - q0) / (s1 - s0), d12 = (q2 - q1) / (s2 - s1);
    const double curv = (d12 - d01) / (s2 - s0);
    double sv = s1;
    // A speed of exactly zero (a C_p clipped at the stagnation value, a wall
    // pressure at the total pressure) puts the stagnation point on that face;
    // a vertex a little beside it would start the march there with xi -> 0 at
    // the floored speed.
    if (curv > 0.0 && q1 > 0.0) sv = std::clamp(0.5 * (s0 + s1) - d01 / (2.0 * curv), s0, s2);
    st.s = sv;
    st.before = sv > s1 ? im : im - 1;
  }
  {
    const int b = st.before;
    const double f = (st.s - out.s[b]) / (out.s[b + 1] - out.s[b]);
    st.x = w.x[b] + f * (w.x[b + 1] - w.x[b]);
    st.y = w.y[b] + f * (w.y[b + 1] - w.y[b]);
    st.x_c = body_x_c(w.frame, st.x, st.y);
  }

  // Orientation in the body frame: counter-clockwise means the first part is
  // the upper surface (XFOIL's DUMP order).
  bool first_upper = true;
  if (w.order == SideOrder::Auto) {
    double area2 = 0.0;
    const double c = std::cos(w.frame.angle), s = std::sin(w.frame.angle);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const double xi = w.x[i] * c + w.y[i] * s, yi = -w.x[i] * s + w.y[i] * c;
      const double xj = w.x[j] * c + w.y[j] * s, yj = -w.x[j] * s + w.y[j] * c;
      area2 += xi * yj - xj * yi;
    }
    first_upper = area2 > 0.0;
  } else {
    first_upper = w.order == SideOrder::FirstIsUpper;
  }

  const double eps = 1e-9 * length;
  SideFaces first, second;
  first.side = first_upper ? Side::Upper : Side::Lower;
  second.side = first_upper ? Side::Lower : Side::Upper;
  for (int i = st.before; i >= 0; --i) {
    const double xi = st.s - out.s[i];
    if (xi <= eps) {
      out.at_stagnation.push_back(i);
      continue;
    }
    first.faces.push_back(i);
    first.xi.push_back(xi);
  }
  for (int i = st.before + 1; i < static_cast<int>(n); ++i) {
    const double xi = out.s[i] - st.s;
    if (xi <= eps) {
      out.at_stagnation.push_back(i);
      continue;
    }
    second.faces.push_back(i);
    second.xi.push_back(xi);
  }
  for (std::size_t i = 0; i < n; ++i) out.ue[i] = std::max(std::abs(u[i]), kUeFloor);
  for (SideFaces* sf : {&first, &second}) {
    if (static_cast<int>(sf->faces.size()) < kMinFacesPerSide) {
      fail(std::string("only ") + std::to_string(sf->faces.size()) +
           " faces between the stagnation point (arc length " + std::to_string(st.s) +
           ") and the " + (sf->side == Side::Upper ? "upper" : "lower") +
           " trailing edge; at least " + std::to_string(kMinFacesPerSide) +
           " are needed (is the stagnation point at the end of the array?)");
    }
    for (int f : sf->faces) sf->ue.push_back(out.ue[f]);
  }
  out.upper = first_upper ? first : second;
  out.lower = first_upper ? second : first;
  return out;
}

}  // namespace osprey::transition
