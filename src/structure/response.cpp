#include "structure/response.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace osprey::structure {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, ',')) f.push_back(trim(cur));
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

// The shortest %g text (12 to 17 digits) that reads back as `v`.
std::string exact_text(double v) {
  char b[40];
  for (int prec = 12; prec <= 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

bool all_nan(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isnan(x)) return false;
  return true;
}

}  // namespace

void ResponseSeries::clear() {
  *this = ResponseSeries{};
}

void ResponseSeries::append(const SectionMotion& m, const AeroLoads& l) {
  tau.push_back(m.tau);
  h_over_b.push_back(m.h_over_b);
  alpha_deg.push_back(m.alpha * kRadToDeg);
  eta1.push_back(m.eta[0]);
  eta2.push_back(m.eta[1]);
  cl.push_back(l.cl);
  cm.push_back(l.cm_ea);
  cd.push_back(l.cd);
  has_eta = has_loads = true;
}

std::string response_csv_text(const ResponseSeries& r) {
  std::string out = "tau,h_over_b,alpha_deg,eta1,eta2,cl,cm,cd\n";
  out.reserve(out.size() + r.size() * 8 * 18);
  const double nan = std::nan("");
  for (size_t i = 0; i < r.size(); ++i) {
    double e1 = r.has_eta ? r.eta1[i] : nan, e2 = r.has_eta ? r.eta2[i] : nan;
    double l1 = r.has_loads ? r.cl[i] : nan, l2 = r.has_loads ? r.cm[i] : nan,
           l3 = r.has_loads ? r.cd[i] : nan;
    // Every value in the shortest text that reads back exactly: times closer
    // than 1e-12 relative must not merge (they must increase strictly), and a
    // record read back (a stopped ROM search reusing its finished runs,
    // rom_driver.cpp) must give the model of the run that wrote it, bit for bit.
    for (double v : {r.tau[i], r.h_over_b[i], r.alpha_deg[i], e1, e2, l1, l2, l3}) {
      out += exact_text(v);
      out += ',';
    }
    out.back() = '\n';
  }
  return out;
}

void write_response_csv(const std::string& path, const ResponseSeries& r) {
  write_file_atomic(path, response_csv_text(r));
}

ResponseSeries read_response_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open response file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_response_csv(ss.str(), path);
}

ResponseSeries parse_response_csv(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = split(t);
    break;
  }
  if (header.empty()) throw InputError(name + ": empty response file (no header line)");
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* req : {"tau", "h_over_b", "alpha_deg"})
    if (!col.count(req))
      throw InputError(name + ": line " + std::to_string(lineno) + ": required column '" + req +
                       "' missing from the header");
  const char* names[8] = {"tau", "h_over_b", "alpha_deg", "eta1", "eta2", "cl", "cm", "cd"};
  std::vector<double> data[8];
  bool present[8];
  for (int k = 0; k < 8; ++k) present[k] = col.count(names[k]) > 0;

  while (std::getline(in, line)) {
    ++lineno;
    std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    auto f = split(t);
    if (f.size() != header.size())
      throw InputError(name + ": line " + std::to_string(lineno) + ": " + std::to_string(f.size()) +
                       " fields where the header has " + std::to_string(header.size()));
    for (int k = 0; k < 8; ++k) {
      if (!present[k]) continue;
      const std::string& s = f[col[names[k]]];
      char* end = nullptr;
      double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0')
        throw InputError(name + ": line " + std::to_string(lineno) + ", column '" + names[k] +
                         "': not a number: '" + s + "'");
      if (k < 3 && !std::isfinite(v))
        throw InputError(name + ": line " + std::to_string(lineno) + ", column '" + names[k] +
                         "': value must be finite");
      data[k].push_back(v);
    }
    size_t n = data[0].size();
    if (n > 1 && !(data[0][n - 1] > data[0][n - 2]))
      throw InputError(name + ": line " + std::to_string(lineno) +
                       ", column 'tau': times must increase strictly");
  }
  if (data[0].size() < 3)
    throw InputError(name + ": fewer than 3 data rows (" + std::to_string(data[0].size()) + ")");

  ResponseSeries r;
  r.tau = std::move(data[0]);
  r.h_over_b = std::move(data[1]);
  r.alpha_deg = std::move(data[2]);
  if (present[3] != present[4])
    throw InputError(name + ": columns eta1 and eta2 must be given together");
  if (present[3] && !(all_nan(data[3]) && all_nan(data[4]))) {
    r.eta1 = std::move(data[3]);
    r.eta2 = std::move(data[4]);
    r.has_eta = true;
  }
  if (present[5] && present[6] && !(all_nan(data[5]) && all_nan(data[6]))) {
    r.cl = std::move(data[5]);
    r.cm = std::move(data[6]);
    r.cd = present[7] ? std::move(data[7]) : std::vector<double>(r.tau.size(), 0.0);
    r.has_loads = true;
  }
  return r;
}

namespace {

void put_series(StateWriter& w, const std::string& key, const std::vector<double>& v) {
  w.put(key + ".n", static_cast<long long>(v.size()));
  for (double x : v) w.put(key, x);
}

std::vector<double> get_series(StateReader& r, const std::string& key) {
  const long long n = r.integer(key + ".n");
  if (n < 0 || static_cast<unsigned long long>(n) > r.remaining())
    throw InputError(r.what() + ": damaged (the series '" + key + "' has " + std::to_string(n) +
                     " values, " + std::to_string(r.remaining()) + " are left)");
  std::vector<double> v(static_cast<size_t>(n));
  for (auto& x : v) x = r.real(key);
  return v;
}

}  // namespace

void write_response_state(StateWriter& w, const ResponseSeries& r) {
  w.put("has_eta", static_cast<long long>(r.has_eta));
  w.put("has_loads", static_cast<long long>(r.has_loads));
  put_series(w, "tau", r.tau);
  put_series(w, "h_over_b", r.h_over_b);
  put_series(w, "alpha_deg", r.alpha_deg);
  put_series(w, "eta1", r.eta1);
  put_series(w, "eta2", r.eta2);
  put_series(w, "cl", r.cl);
  put_series(w, "cm", r.cm);
  put_series(w, "cd", r.cd);
}

ResponseSeries read_response_state(StateReader& r) {
  ResponseSeries s;
  s.has_eta = r.integer("has_eta") != 0;
  s.has_loads = r.integer("has_loads") != 0;
  s.tau = get_series(r, "tau");
  s.h_over_b = get_series(r, "h_over_b");
  s.alpha_deg = get_series(r, "alpha_deg");
  s.eta1 = get_series(r, "eta1");
  s.eta2 = get_series(r, "eta2");
  s.cl = get_series(r, "cl");
  s.cm = get_series(r, "cm");
  s.cd = get_series(r, "cd");
  // One sample per step in every series the record has.
  const size_t n = s.tau.size();
  auto fits = [&](const std::vector<double>& v, bool optional) {
    return v.size() == n || (optional && v.empty());
  };
  if (!fits(s.h_over_b, false) || !fits(s.alpha_deg, false) || !fits(s.eta1, !s.has_eta) ||
      !fits(s.eta2, !s.has_eta) || !fits(s.cl, !s.has_loads) || !fits(s.cm, !s.has_loads) ||
      !fits(s.cd, !s.has_loads))
    throw InputError(r.what() + ": damaged (the response series have different lengths)");
  return s;
}

}  // namespace osprey::structure
