// Plot3D 2-D reader and writer (formatted and unformatted, see plot3d.hpp).
#include "mesh/plot3d.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace osprey::mesh {
namespace {

[[noreturn]] void bad(const std::string& path, const std::string& why) {
  throw InputError(path + ": " + why);
}

bool looks_formatted(const std::string& data) {
  // Unformatted files start with a small binary record marker (zero bytes);
  // formatted files are printable text.
  size_t n = std::min<size_t>(data.size(), 256);
  for (size_t k = 0; k < n; ++k) {
    unsigned char c = static_cast<unsigned char>(data[k]);
    if (!(std::isprint(c) || std::isspace(c))) return false;
  }
  return n > 0;
}

// ---- formatted

Grid read_formatted(const std::string& path, const std::string& data, Plot3dLayout& lay) {
  std::vector<double> v;
  std::vector<bool> is_int;  // for the header tokens only
  v.reserve(data.size() / 20);
  const char* p = data.c_str();
  const char* end = p + data.size();
  while (p < end) {
    while (p < end && (std::isspace(static_cast<unsigned char>(*p)) || *p == ',')) ++p;
    if (p >= end) break;
    char* q = nullptr;
    double x = std::strtod(p, &q);
    if (q == p || (q < end && (*q == 'D' || *q == 'd'))) {
      // Fortran 'D' exponents: copy the token (up to a separator, so that a
      // comma-separated neighbour is not swallowed), replace D by E, parse
      // again; the whole token must be the number ("1.5D" and "1.5Dx" are not).
      const char* t = p;
      while (t < end && *t != ',' && !std::isspace(static_cast<unsigned char>(*t))) ++t;
      std::string tok(p, t);
      for (char& c : tok)
        if (c == 'D' || c == 'd') c = 'E';
      char* qq = nullptr;
      x = std::strtod(tok.c_str(), &qq);
      if (tok.empty() || qq != tok.c_str() + tok.size()) {
        size_t line = 1 + std::count(data.c_str(), p, '\n');
        bad(path, "line " + std::to_string(line) + ": '" + std::string(p, t) + "' is not a number");
      }
      q = const_cast<char*>(t);
    }
    if (is_int.size() < 64) {
      bool integral = true;
      for (const char* c = p; c < q; ++c)
        if (!(std::isdigit(static_cast<unsigned char>(*c)) || *c == '+' || *c == '-'))
          integral = false;
      is_int.push_back(integral);
    }
    v.push_back(x);
    p = q;
  }
  // Header hypotheses: (multi-block?, coordinates per node 2 or 3).
  auto try_layout = [&](bool multi, int dims, Grid& g) -> bool {
    size_t h = 0;
    size_t nb = 1;
    if (multi) {
      if (v.empty() || !is_int[0] || v[0] < 1 || v[0] > 1e6) return false;
      nb = static_cast<size_t>(v[0]);
      h = 1;
    }
    size_t nhead = h + nb * dims;
    if (v.size() < nhead || nhead > is_int.size()) return false;
    size_t total = nhead;
    std::vector<std::array<long, 3>> sz(nb);
    for (size_t b = 0; b < nb; ++b) {
      for (int d = 0; d < dims; ++d) {
        size_t t = h + b * dims + d;
        // A dimension beyond the count of numbers cannot fit (and a long run
        // of digits reads as inf, which no integer type holds).
        if (!is_int[t] || !(v[t] >= 1 && v[t] <= static_cast<double>(v.size()))) return false;
        sz[b][d] = static_cast<long>(v[t]);
      }
      if (sz[b][0] < 2 || sz[b][1] < 2 || (dims == 3 && sz[b][2] != 1)) return false;
      // The nodes must be in the file, and block sizes are ints.
      const size_t nodes = static_cast<size_t>(sz[b][0]) * static_cast<size_t>(sz[b][1]);
      if (nodes > v.size() || nodes > static_cast<size_t>(std::numeric_limits<int>::max()))
        return false;
      total += static_cast<size_t>(dims) * nodes;
    }
    if (total != v.size()) return false;
    g.blocks.assign(nb, Block{});
    size_t at = nhead;
    for (size_t b = 0; b < nb; ++b) {
      Block& bl = g.blocks[b];
      bl.name = "block" + std::to_string(b);
      bl.resize(static_cast<int>(sz[b][0] - 1), static_cast<int>(sz[b][1] - 1));
      const size_t n = bl.x.size();
      for (size_t k = 0; k < n; ++k) bl.x[k] = v[at + k];
      for (size_t k = 0; k < n; ++k) bl.y[k] = v[at + n + k];
      at += dims * n;
    }
    lay.multi_block = multi;
    lay.three_d = dims == 3;
    return true;
  };
  Grid g;
  for (auto [multi, dims] :
       {std::pair{true, 2}, std::pair{false, 2}, std::pair{true, 3}, std::pair{false, 3}})
    if (try_layout(multi, dims, g)) {
      lay.formatted = true;
      return g;
    }
  bad(path, "formatted Plot3D: " + std::to_string(v.size()) +
                " numbers fit no 2-D layout ([nblocks] ni nj [nk=1] per block, then x, y [, z])");
}

// ---- unformatted

struct RecordReader {
  const std::string& d;
  const std::string& path;
  bool big;
  size_t at = 0;
  uint32_t u32(size_t pos) const {
    unsigned char b[4];
    std::memcpy(b, d.data() + pos, 4);
    return big ? (uint32_t(b[0]) << 24 | uint32_t(b[1]) << 16 | uint32_t(b[2]) << 8 | b[3])
               : (uint32_t(b[3]) << 24 | uint32_t(b[2]) << 16 | uint32_t(b[1]) << 8 | b[0]);
  }
  // Returns the record's payload offset and length; throws if the framing is broken.
  std::pair<size_t, size_t> next() {
    if (at + 4 > d.size()) bad(path, "unformatted Plot3D: file ends inside a record marker");
    uint32_t n = u32(at);
    if (at + 8 + n > d.size() || u32(at + 4 + n) != n)
      bad(path, "unformatted Plot3D: broken record at byte " + std::to_string(at) +
                    " (length markers do not match)");
    std::pair<size_t, size_t> r{at + 4, n};
    at += 8 + n;
    return r;
  }
  int32_t i32(size_t pos) const { return static_cast<int32_t>(u32(pos)); }
  double real(size_t pos, int bytes) const {
    unsigned char b[8];
    std::memcpy(b, d.data() + pos, bytes);
    if (big) std::reverse(b, b + bytes);
    if (bytes == 8) {
      double x;
      std::memcpy(&x, b, 8);
      return x;
    }
    float f;
    std::memcpy(&f, b, 4);
    return f;
  }
};

bool framing_ok(const std::string& d, bool big) {
  if (d.size() < 8) return false;
  RecordReader r{d, "", big};
  uint32_t n = r.u32(0);
  return n > 0 && 8 + static_cast<size_t>(n) <= d.size() && r.u32(4 + n) == n;
}

Grid read_unformatted(const std::string& path, const std::string& data, Plot3dLayout& lay) {
  bool big;
  if (framing_ok(data, false))
    big = false;
  else if (framing_ok(data, true))
    big = true;
  else
    bad(path, "unformatted Plot3D: no 4-byte record marker in either byte order at the start");
  RecordReader r{data, path, big};
  auto [p0, n0] = r.next();
  size_t nb = 1;
  size_t dims_pos, dims_len;
  if (n0 == 4) {
    lay.multi_block = true;
    int32_t v = r.i32(p0);
    if (v < 1) bad(path, "unformatted Plot3D: block count " + std::to_string(v));
    nb = static_cast<size_t>(v);
    auto [p1, n1] = r.next();
    dims_pos = p1;
    dims_len = n1;
  } else {
    lay.multi_block = false;
    dims_pos = p0;
    dims_len = n0;
  }
  int dims = 0;
  if (dims_len == 8 * nb)
    dims = 2;
  else if (dims_len == 12 * nb)
    dims = 3;
  else
    bad(path, "unformatted Plot3D: dimension record of " + std::to_string(dims_len) +
                  " bytes for " + std::to_string(nb) + " blocks");
  Grid g;
  g.blocks.resize(nb);
  std::vector<std::array<int, 3>> sz(nb);
  for (size_t b = 0; b < nb; ++b) {
    for (int k = 0; k < dims; ++k) sz[b][k] = r.i32(dims_pos + 4 * (b * dims + k));
    if (sz[b][0] < 2 || sz[b][1] < 2 || (dims == 3 && sz[b][2] != 1))
      bad(path, "unformatted Plot3D: block " + std::to_string(b) + " has dimensions " +
                    std::to_string(sz[b][0]) + " x " + std::to_string(sz[b][1]) +
                    (dims == 3 ? " x " + std::to_string(sz[b][2]) : std::string()) +
                    " (2-D needs ni, nj >= 2 and nk = 1)");
  }
  int prec = 0;
  for (size_t b = 0; b < nb; ++b) {
    Block& bl = g.blocks[b];
    bl.name = "block" + std::to_string(b);
    auto [p, len] = r.next();
    // The record must hold the nodes before they are allocated: dimensions
    // up to 2^31 - 1 would otherwise ask for up to 2^62 nodes.
    const size_t n = static_cast<size_t>(sz[b][0]) * static_cast<size_t>(sz[b][1]);
    if (n > len / 4)
      bad(path, "unformatted Plot3D: block " + std::to_string(b) + " has " +
                    std::to_string(sz[b][0]) + " x " + std::to_string(sz[b][1]) +
                    " nodes; its coordinate record of " + std::to_string(len) +
                    " bytes cannot hold them");
    bl.resize(sz[b][0] - 1, sz[b][1] - 1);
    // One record with all coordinates (the usual layout) or one per coordinate.
    bool per_coord = false;
    int bytes = 0;
    if (len == dims * n * 8 || len == dims * n * 4) {
      bytes = static_cast<int>(len / (dims * n));
    } else if (len == n * 8 || len == n * 4) {
      bytes = static_cast<int>(len / n);
      per_coord = true;
    } else {
      bad(path, "unformatted Plot3D: coordinate record of block " + std::to_string(b) + " has " +
                    std::to_string(len) + " bytes, expected " + std::to_string(dims * n * 8) +
                    " (double) or " + std::to_string(dims * n * 4) + " (single)");
    }
    if (prec != 0 && prec != bytes) bad(path, "unformatted Plot3D: mixed real precision");
    prec = bytes;
    for (size_t k = 0; k < n; ++k) bl.x[k] = r.real(p + k * bytes, bytes);
    if (per_coord) {
      auto [py, ly] = r.next();
      if (ly != len) bad(path, "unformatted Plot3D: y record length differs from x");
      p = py;
      for (size_t k = 0; k < n; ++k) bl.y[k] = r.real(p + k * bytes, bytes);
      if (dims == 3) r.next();
    } else {
      for (size_t k = 0; k < n; ++k) bl.y[k] = r.real(p + (n + k) * bytes, bytes);
    }
  }
  if (r.at != data.size())
    bad(path, "unformatted Plot3D: " + std::to_string(data.size() - r.at) +
                  " bytes after the last block");
  lay.formatted = false;
  lay.double_precision = prec == 8;
  lay.big_endian = big;
  lay.three_d = dims == 3;
  return g;
}

// ---- writing

void put_u32(std::string& s, uint32_t v, bool big) {
  unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                        static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
  if (big) std::reverse(b, b + 4);
  s.append(reinterpret_cast<char*>(b), 4);
}

void put_real(std::string& s, double v, bool dbl, bool big) {
  unsigned char b[8];
  int n = dbl ? 8 : 4;
  if (dbl) {
    std::memcpy(b, &v, 8);
  } else {
    float f = static_cast<float>(v);
    std::memcpy(b, &f, 4);
  }
  if (big) std::reverse(b, b + n);
  s.append(reinterpret_cast<char*>(b), n);
}

}  // namespace

Grid read_plot3d(const std::string& path, Plot3dFormat format, Plot3dLayout* found) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open Plot3D file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  if (data.empty()) bad(path, "empty Plot3D file");
  Plot3dLayout lay;
  bool formatted =
      format == Plot3dFormat::Formatted || (format == Plot3dFormat::Auto && looks_formatted(data));
  Grid g = formatted ? read_formatted(path, data, lay) : read_unformatted(path, data, lay);
  for (auto& b : g.blocks)
    for (size_t k = 0; k < b.x.size(); ++k)
      if (!std::isfinite(b.x[k]) || !std::isfinite(b.y[k]))
        bad(path, "non-finite coordinate in block '" + b.name + "' node " + std::to_string(k));
  if (found) *found = lay;
  return g;
}

std::string plot3d_bytes(const Grid& g, const Plot3dLayout& lay) {
  if (!lay.multi_block && g.blocks.size() != 1)
    throw IoError("Plot3D whole (single-grid) format needs exactly one block, grid has " +
                  std::to_string(g.blocks.size()));
  std::string s;
  if (lay.formatted) {
    std::ostringstream os;
    if (lay.multi_block) os << g.blocks.size() << "\n";
    for (auto& b : g.blocks) os << b.nodes_i() << " " << b.nodes_j() << "\n";
    char buf[40];
    for (auto& b : g.blocks)
      for (const auto* arr : {&b.x, &b.y}) {
        for (size_t k = 0; k < arr->size(); ++k) {
          // 17 significant digits reproduce any double exactly.
          std::snprintf(buf, sizeof buf, "%24.16e", (*arr)[k]);
          os << buf << ((k % 4 == 3 || k + 1 == arr->size()) ? "\n" : "");
        }
      }
    return os.str();
  }
  const bool big = lay.big_endian, dbl = lay.double_precision;
  if (lay.multi_block) {
    put_u32(s, 4, big);
    put_u32(s, static_cast<uint32_t>(g.blocks.size()), big);
    put_u32(s, 4, big);
  }
  put_u32(s, static_cast<uint32_t>(8 * g.blocks.size()), big);
  for (auto& b : g.blocks) {
    put_u32(s, static_cast<uint32_t>(b.nodes_i()), big);
    put_u32(s, static_cast<uint32_t>(b.nodes_j()), big);
  }
  put_u32(s, static_cast<uint32_t>(8 * g.blocks.size()), big);
  for (auto& b : g.blocks) {
    const uint32_t len = static_cast<uint32_t>(2 * b.x.size() * (dbl ? 8 : 4));
    put_u32(s, len, big);
    for (double v : b.x) put_real(s, v, dbl, big);
    for (double v : b.y) put_real(s, v, dbl, big);
    put_u32(s, len, big);
  }
  return s;
}

void write_plot3d(const Grid& g, const std::string& path, const Plot3dLayout& layout) {
  write_file_atomic(path, plot3d_bytes(g, layout));
}

}  // namespace osprey::mesh
