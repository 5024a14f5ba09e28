// Readers for the XFOIL 6.99 reference dumps in tests/transition/data/xfoil
// (see data/README.md): the DUMP (.bl), the by-side DMP (.bl2) and the polar
// (.pol). A file that cannot be opened throws, so that a missing reference
// fails the test instead of comparing against nothing. Test helper, header only.
#pragma once
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "transition/surface.hpp"

namespace osprey::transition::testing {

// Folder of the reference data (in the repository).
inline std::string xfoil_data_dir() {
  return std::string(OSPREY_SOURCE_DIR) + "/tests/transition/data/xfoil";
}

inline std::string case_path(const std::string& dir, int ncrit, double alpha,
                             const std::string& ext) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s/n0012_Re2.88e6_M0.16_N%d/n0012_Re2.88e6_M0.16_N%d_a%05.2f.%s",
                dir.c_str(), ncrit, ncrit, alpha, ext.c_str());
  return buf;
}

inline std::vector<std::vector<double>> numeric_rows(const std::string& path,
                                                     std::vector<int>* blocks) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the XFOIL reference file");
  std::vector<std::vector<double>> rows;
  std::string line;
  int block = 0;
  bool in_block = false;
  while (std::getline(in, line)) {
    if (line.find('#') != std::string::npos) continue;
    std::istringstream ss(line);
    std::vector<double> v;
    double d;
    while (ss >> d) v.push_back(d);
    if (v.empty()) {
      if (in_block) ++block;
      in_block = false;
      continue;
    }
    in_block = true;
    rows.push_back(v);
    if (blocks) blocks->push_back(block);
  }
  return rows;
}

// Surface points of a DUMP (12-column lines; the wake has 8) as the
// acceptance check converts them: x, y and the signed U_e/V_inf.
inline WallSurface read_dump(const std::string& path, double mach, double reynolds) {
  WallSurface w;
  for (const auto& v : numeric_rows(path, nullptr)) {
    if (v.size() < 12) continue;
    w.x.push_back(v[1]);
    w.y.push_back(v[2]);
    w.ue.push_back(v[3]);
  }
  w.free_stream.mach = mach;
  w.free_stream.reynolds = reynolds;
  return w;
}

// One side of a DMP: stations from the stagnation point to the trailing edge.
struct DmpSide {
  std::vector<double> s, x, dstar, theta, hk, n;
};

// side 0: upper (stagnation to upper TE), 1: lower.
inline DmpSide read_dmp_side(const std::string& path, int side) {
  std::vector<int> blocks;
  const auto rows = numeric_rows(path, &blocks);
  DmpSide d;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (blocks[i] != side || rows[i].size() < 24) continue;
    d.s.push_back(rows[i][0]);
    d.x.push_back(rows[i][1]);
    d.dstar.push_back(rows[i][4]);
    d.theta.push_back(rows[i][5]);
    d.hk.push_back(rows[i][9]);
    d.n.push_back(rows[i][22]);
  }
  return d;
}

// Top_Xtr and Bot_Xtr of the polar line for alpha.
inline bool polar_xtr(const std::string& path, double alpha, double& top, double& bot) {
  for (const auto& v : numeric_rows(path, nullptr)) {
    if (v.size() == 9 && std::abs(v[0] - alpha) < 1e-6) {
      top = v[5];
      bot = v[6];
      return true;
    }
  }
  return false;
}

}  // namespace osprey::transition::testing
