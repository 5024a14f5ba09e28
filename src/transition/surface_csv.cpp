// Surface CSV reader and boundary-layer table writer (see surface_csv.hpp).
#include "transition/surface_csv.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace osprey::transition {
namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string r;
  for (char c : s) {
    if (!std::isspace(static_cast<unsigned char>(c))) r += c;
  }
  return r;
}

// "line N" of row i, or "row i" (from 0) for a table built without lines.
std::string line_of(const SurfaceTable& t, std::size_t i) {
  return t.line.size() == t.x.size() ? "line " + std::to_string(t.line[i])
                                     : "row " + std::to_string(i);
}

// "<path>:<line>" of row i (the reader's format), or "<path>: row i".
std::string where(const SurfaceTable& t, std::size_t i) {
  return t.line.size() == t.x.size() ? t.path + ":" + std::to_string(t.line[i])
                                     : t.path + ": row " + std::to_string(i);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

}  // namespace

SurfaceTable parse_surface_csv(const std::string& text, const std::string& name) {
  SurfaceTable t;
  t.path = name;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  int ix = -1, iy = -1, iv = -1;
  std::vector<std::string> header;
  auto where = [&](int col) {
    std::string w = name + ":" + std::to_string(lineno);
    if (col >= 0) w += ": column " + std::to_string(col + 1) + " ('" + header[col] + "')";
    return w;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string tl = trim(line);
    if (tl.empty() || tl[0] == '#') continue;
    const std::vector<std::string> f = split_commas(tl);
    if (header.empty()) {
      header = f;
      for (int i = 0; i < static_cast<int>(f.size()); ++i) {
        const std::string h = lower(f[i]);
        if (h == "x") ix = i;
        if (h == "y") iy = i;
        if (h == "ue" || h == "cp") {
          if (iv >= 0) throw InputError(where(-1) + ": header has both 'ue' and 'cp'; give one");
          iv = i;
          t.quantity =
              h == "ue" ? SurfaceQuantity::EdgeSpeed : SurfaceQuantity::PressureCoefficient;
        }
      }
      if (ix < 0 || iy < 0 || iv < 0) {
        throw InputError(where(-1) + ": header '" + tl +
                         "' must name the columns x, y and ue (U_e/U_inf) or cp");
      }
      continue;
    }
    const int need = std::max({ix, iy, iv}) + 1;
    if (static_cast<int>(f.size()) < need) {
      throw InputError(where(-1) + ": " + std::to_string(f.size()) + " fields, expected at least " +
                       std::to_string(need) + " (x, y, " +
                       (t.quantity == SurfaceQuantity::EdgeSpeed ? "ue" : "cp") + ")");
    }
    double vals[3];
    const int cols[3] = {ix, iy, iv};
    for (int c = 0; c < 3; ++c) {
      const std::string& s = f[cols[c]];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
        throw InputError(where(cols[c]) + ": cannot read '" + s + "' as a finite number");
      }
      vals[c] = v;
    }
    t.x.push_back(vals[0]);
    t.y.push_back(vals[1]);
    t.value.push_back(vals[2]);
    t.line.push_back(lineno);
  }
  if (header.empty()) throw InputError(name + ": empty file (no header line)");
  if (t.x.empty()) throw InputError(name + ": no data rows after the header");
  return t;
}

SurfaceTable read_surface_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const SurfaceTable t = parse_surface_csv(ss.str(), path);
  check_surface_order(t);
  return t;
}

void check_surface_order(const SurfaceTable& t) {
  const std::size_t n = t.x.size();
  const std::string rule =
      "rows must run from one trailing edge around the leading edge to the other (x falling to "
      "its smallest value, then rising), as in an XFOIL DUMP";
  const std::size_t le =
      static_cast<std::size_t>(std::min_element(t.x.begin(), t.x.end()) - t.x.begin());
  const std::string le_at = "the leading edge (smallest x, " + line_of(t, le) + ")";
  // Coincident in the sense of split_surface, so that it never refuses a
  // table that passed here with face numbers instead of lines.
  double length = 0.0;
  for (std::size_t i = 1; i < n; ++i)
    length += std::hypot(t.x[i] - t.x[i - 1], t.y[i] - t.y[i - 1]);
  for (std::size_t i = 1; i < n; ++i) {
    if (!(std::hypot(t.x[i] - t.x[i - 1], t.y[i] - t.y[i - 1]) > 1e-12 * length)) {
      throw InputError(where(t, i) + ": the point (x, y) of " + line_of(t, i - 1) +
                       " repeated; each row must be a new point of the surface");
    }
    const bool before = i <= le;
    if (before ? t.x[i] > t.x[i - 1] : t.x[i] < t.x[i - 1]) {
      throw InputError(where(t, i) + ": x = " + num(t.x[i]) + " is " +
                       (before ? "larger" : "smaller") + " than x = " + num(t.x[i - 1]) + " on " +
                       line_of(t, i - 1) + (before ? " before " : " after ") + le_at + ": " + rule);
    }
  }
  const std::size_t counts[2] = {le, n - 1 - le};
  for (int side = 0; side < 2; ++side) {
    if (counts[side] < static_cast<std::size_t>(kMinFacesPerSide)) {
      throw InputError(t.path + ": only " + std::to_string(counts[side]) + " rows " +
                       (side == 0 ? "before " : "after ") + le_at +
                       "; each surface needs at least " + std::to_string(kMinFacesPerSide) +
                       " besides it: " + rule);
    }
  }
}

double stagnation_cp(const FreeStream& fs) {
  const double m2 = fs.mach * fs.mach;
  if (!(m2 > 0.0)) return 1.0;
  const double g = fs.gamma;
  // expm1/log1p: no cancellation at small M, where C_p0 -> 1 + M^2/4.
  return 2.0 / (g * m2) * std::expm1(g / (g - 1.0) * std::log1p(0.5 * (g - 1.0) * m2));
}

WallSurface wall_surface_from_table(const SurfaceTable& t, const FreeStream& fs,
                                    CpClipping* clipping) {
  WallSurface w;
  w.x = t.x;
  w.y = t.y;
  w.free_stream = fs;
  if (t.quantity == SurfaceQuantity::EdgeSpeed) {
    w.ue = t.value;
    return w;
  }
  validate(fs);
  CpClipping c;
  c.cp0 = stagnation_cp(fs);
  w.ue.resize(t.value.size());
  for (std::size_t i = 0; i < t.value.size(); ++i) {
    const double excess = t.value[i] - c.cp0;
    if (excess > c.tolerance) {
      throw InputError(
          where(t, i) + ": cp " + num(t.value[i]) + " is above the stagnation value C_p0 = " +
          num(c.cp0) + " (isentropic, M " + num(fs.mach) + ", gamma " + num(fs.gamma) + ") by " +
          num(excess) + ", more than the tolerance " + num(c.tolerance) +
          " within which it is clipped: check --mach, or give the edge speed (a ue column) "
          "for a C_p from another compressibility rule");
    }
    if (excess > 0.0) {
      // Clipped to the stagnation value: no speed, as the isentropic relation's floor gives.
      ++c.clipped;
      if (excess > c.max_excess) {
        c.max_excess = excess;
        c.max_excess_line = i < t.line.size() ? t.line[i] : 0;
      }
      w.ue[i] = 0.0;
    } else {
      w.ue[i] = edge_speed_from_cp(t.value[i], fs);
    }
  }
  if (clipping) *clipping = c;
  return w;
}

std::string format_bl_csv(const TransitionResult& r) {
  std::string out =
      "surface,s,x,ue,theta,dstar,H,Hk,cf,N,gamma,y,x_c,re_theta,cf_inf,sqrt_ctau,regime,inverse\n";
  char buf[512];
  for (const SurfaceResult* sr : {&r.upper, &r.lower}) {
    for (int i : sr->faces) {
      const FaceResult& f = r.faces[i];
      std::snprintf(
          buf, sizeof buf,
          "%s,%.7g,%.7g,%.7g,%.7g,%.7g,%.6g,%.6g,%.7g,%.6g,%.6g,%.7g,%.7g,%.6g,%.7g,%.6g,%s,%d\n",
          sr->side == Side::Upper ? "upper" : "lower", f.s, f.x, f.ue, f.theta, f.dstar, f.h, f.hk,
          f.cf, f.n, f.gamma, f.y, f.x_c, f.re_theta, f.cf_inf, f.sqrt_ctau,
          f.regime == Regime::Laminar ? "laminar" : "turbulent", f.inverse ? 1 : 0);
      out += buf;
    }
  }
  return out;
}

}  // namespace osprey::transition
