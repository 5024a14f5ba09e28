#include "mesh/partition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <sstream>

#include "core/error.hpp"

namespace osprey::mesh {
namespace {

// Cut positions of n cells into `parts` pieces of whole units of `m` cells,
// as even as the units allow; empty when a piece would have < 2 units.
std::vector<int> cuts(int n, int parts, int m) {
  const int units = n / m;
  std::vector<int> c(parts + 1);
  for (int k = 0; k <= parts; ++k)
    c[k] = static_cast<int>(std::lround(static_cast<double>(k) * units / parts)) * m;
  c[parts] = n;
  for (int k = 0; k < parts; ++k)
    if (c[k + 1] - c[k] < 2 * m) return {};
  return c;
}

int largest_gap(const std::vector<int>& c) {
  int g = 0;
  for (size_t k = 0; k + 1 < c.size(); ++k) g = std::max(g, c[k + 1] - c[k]);
  return g;
}

}  // namespace

int Partition::piece_at(int b, int i, int j) const {
  const auto& ic = icut[b];
  const auto& jc = jcut[b];
  const int pi = static_cast<int>(std::upper_bound(ic.begin(), ic.end(), i) - ic.begin()) - 1;
  const int pj = static_cast<int>(std::upper_bound(jc.begin(), jc.end(), j) - jc.begin()) - 1;
  int first = 0;
  for (int k = 0; k < b; ++k) first += px[k] * py[k];
  return first + std::clamp(pj, 0, py[b] - 1) * px[b] + std::clamp(pi, 0, px[b] - 1);
}

std::vector<long> Partition::cells_per_rank() const {
  std::vector<long> c(ranks, 0);
  for (auto& p : pieces) c[p.rank] += p.cells();
  return c;
}

double Partition::imbalance() const {
  const auto c = cells_per_rank();
  const double mean = std::accumulate(c.begin(), c.end(), 0.0) / ranks;
  return *std::max_element(c.begin(), c.end()) / mean - 1.0;
}

std::string Partition::describe() const {
  std::ostringstream os;
  os << pieces.size() << " piece(s) on " << ranks << " rank(s)";
  for (size_t b = 0; b < px.size(); ++b)
    os << (b ? ", " : ": ") << "block " << b << " " << px[b] << "x" << py[b];
  os << "; cells per rank";
  for (long c : cells_per_rank()) os << " " << c;
  char buf[64];
  std::snprintf(buf, sizeof buf, " (imbalance %.1f%%)", 100.0 * imbalance());
  os << buf;
  return os.str();
}

Partition partition_grid(const Grid& g, int ranks, int multiple) {
  Partition p;
  p.ranks = ranks;
  const int nb = static_cast<int>(g.blocks.size());
  std::vector<int> share(nb, 1);
  std::vector<int> owner(nb, -1);  // fewer ranks than blocks: the rank of each whole block
  if (ranks >= nb) {
    // Rank shares proportional to the cells (largest remainder), at least one each.
    const double total = static_cast<double>(g.cells());
    std::vector<std::pair<double, int>> rem;
    int given = 0;
    for (int b = 0; b < nb; ++b) {
      const double q = ranks * static_cast<double>(g.blocks[b].ni) * g.blocks[b].nj / total;
      share[b] = std::max(1, static_cast<int>(std::floor(q)));
      given += share[b];
      rem.emplace_back(-(q - std::floor(q)), b);
    }
    std::sort(rem.begin(), rem.end());
    for (size_t k = 0; given < ranks; k = (k + 1) % rem.size(), ++given) ++share[rem[k].second];
    while (given > ranks) {  // the minimum of one each overshot: take back from the largest
      --*std::max_element(share.begin(), share.end());
      --given;
    }
  } else {
    // Longest-processing-time assignment of whole blocks.
    std::vector<int> order(nb);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return static_cast<long>(g.blocks[a].ni) * g.blocks[a].nj >
             static_cast<long>(g.blocks[b].ni) * g.blocks[b].nj;
    });
    std::vector<long> load(ranks, 0);
    for (int b : order) {
      const int r = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
      owner[b] = r;
      load[r] += static_cast<long>(g.blocks[b].ni) * g.blocks[b].nj;
    }
  }
  // Tests: OSPREY_PIECES_J=k prefers k pieces along j (cuts along j and
  // four-piece corners on small rank counts); ignored where it cannot be met.
  int want_py = 0;
  if (const char* e = std::getenv("OSPREY_PIECES_J")) want_py = std::atoi(e);
  int next_rank = 0;
  std::vector<int> local_count(ranks, 0);
  for (int b = 0; b < nb; ++b) {
    const Block& blk = g.blocks[b];
    int best_px = -1;
    std::vector<int> bi, bj;
    long best_max = 0, best_cut = 0;
    const bool force = want_py > 0 && share[b] % want_py == 0 &&
                       !cuts(blk.nj, want_py, multiple).empty() &&
                       !cuts(blk.ni, share[b] / want_py, multiple).empty();
    for (int px = 1; px <= share[b]; ++px) {
      if (share[b] % px) continue;
      const int py = share[b] / px;
      if (force && py != want_py) continue;
      auto ci = cuts(blk.ni, px, multiple), cj = cuts(blk.nj, py, multiple);
      if (ci.empty() || cj.empty()) continue;
      const long mx = static_cast<long>(largest_gap(ci)) * largest_gap(cj);
      const long cut = static_cast<long>(px - 1) * blk.nj + static_cast<long>(py - 1) * blk.ni;
      if (best_px < 0 || mx < best_max || (mx == best_max && cut < best_cut)) {
        best_px = px, best_max = mx, best_cut = cut, bi = ci, bj = cj;
      }
    }
    if (best_px < 0)
      throw InputError("block " + std::to_string(b) + " ('" + blk.name + "', " +
                       std::to_string(blk.ni) + " x " + std::to_string(blk.nj) +
                       " cells) cannot be cut into " + std::to_string(share[b]) +
                       " pieces of at least " + std::to_string(2 * multiple) +
                       " cells per direction (multigrid needs cuts at multiples of " +
                       std::to_string(multiple) + "): use fewer ranks or multigrid levels");
    p.px.push_back(best_px);
    p.py.push_back(share[b] / best_px);
    p.icut.push_back(bi);
    p.jcut.push_back(bj);
    for (int pj = 0; pj < p.py.back(); ++pj)
      for (int pi = 0; pi < best_px; ++pi) {
        Piece pc;
        pc.block = b, pc.pi = pi, pc.pj = pj;
        pc.i0 = bi[pi], pc.i1 = bi[pi + 1], pc.j0 = bj[pj], pc.j1 = bj[pj + 1];
        pc.rank = owner[b] >= 0 ? owner[b] : next_rank++;
        pc.local = local_count[pc.rank]++;
        p.pieces.push_back(pc);
      }
  }
  return p;
}

Grid local_grid(const Grid& g, const Partition& p, int rank) {
  Grid out;
  for (const Piece& pc : p.pieces) {
    if (pc.rank != rank) continue;
    const Block& src = g.blocks[pc.block];
    Block b;
    b.name = src.name + "[" + std::to_string(pc.pi) + "," + std::to_string(pc.pj) + "]";
    b.resize(pc.i1 - pc.i0, pc.j1 - pc.j0);
    for (int j = 0; j <= b.nj; ++j)
      for (int i = 0; i <= b.ni; ++i) {
        b.X(i, j) = src.X(pc.i0 + i, pc.j0 + j);
        b.Y(i, j) = src.Y(pc.i0 + i, pc.j0 + j);
      }
    auto halo = [](Side s, int lo, int hi) {
      BoundarySegment h;
      h.side = s, h.begin = lo, h.end = hi;
      h.type = BcType::Outflow;  // a physical type, so topology checks pass; never applied
      h.name = halo_segment_name();
      return h;
    };
    for (Side s : {Side::IMin, Side::IMax, Side::JMin, Side::JMax}) {
      const bool iside = s == Side::IMin || s == Side::IMax;
      const bool outer = s == Side::IMin   ? pc.i0 == 0
                         : s == Side::IMax ? pc.i1 == src.ni
                         : s == Side::JMin ? pc.j0 == 0
                                           : pc.j1 == src.nj;
      const int lo = iside ? pc.j0 : pc.i0, hi = iside ? pc.j1 : pc.i1;
      if (!outer) {
        b.segments.push_back(halo(s, 0, hi - lo));
        continue;
      }
      // The block's own segments on this side, clipped to the piece; every
      // connection goes through the halo exchange (its donor may be anywhere).
      for (const auto& seg : src.segments) {
        if (seg.side != s) continue;
        const int a = std::max(seg.begin, lo), e = std::min(seg.end, hi);
        if (a >= e) continue;
        if (seg.type == BcType::Connection) {
          b.segments.push_back(halo(s, a - lo, e - lo));
        } else {
          BoundarySegment c = seg;
          c.begin = a - lo, c.end = e - lo;
          b.segments.push_back(c);
        }
      }
    }
    out.blocks.push_back(std::move(b));
  }
  return out;
}

}  // namespace osprey::mesh
