#include "kernels/halo.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

#include "core/error.hpp"
#include "kernels/parallel.hpp"
#include "kernels/phase_timer.hpp"
#include "kernels/turbulence.hpp"
#include "kernels/viscous.hpp"

#if defined(OSPREY_HAVE_MPI) && defined(__has_include)
#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>  // Open MPI's extensions: the GPU-awareness query
#endif
#endif

namespace osprey {

using HostInt = Kokkos::View<int*, Layout, HostSpace>;
using HostReal = Kokkos::View<Real*, Layout, HostSpace>;
using RealBuf = Kokkos::View<Real*, Layout, MemSpace>;

namespace {

IntView1 upload(const std::string& label, const std::vector<int>& v) {
  IntView1 d(label, std::max<size_t>(v.size(), 1));
  auto h = Kokkos::create_mirror_view(d);
  for (size_t k = 0; k < v.size(); ++k) h(k) = v[k];
  Kokkos::deep_copy(d, h);
  return d;
}

// A cell of a piece: (global piece index, j, i) in the piece's local indices.
struct CellRef {
  int piece, j, i;
};

// One phase of the exchange: ghost cell <- donor cell pairs, this rank's side.
struct Phase {
  std::vector<int> peers;               // ranks exchanged with (this rank included)
  std::vector<int> send_off, recv_off;  // per peer, into the cell lists (size peers + 1)
  IntView1 sb, sj, si;                  // donor cells this rank sends (local block index)
  IntView1 rb, rj, ri, rswap;           // ghost cells this rank fills, matched in order
  int nsend = 0, nrecv = 0;
  // Packed buffers, allocated once for up to kMaxVals values per cell.
  RealBuf sbuf, rbuf;
};
constexpr int kMaxVals = 7;  // the ghost geometry; cell fields have NVAR

// The lines of one direction, cut into parts (segments) by the pieces they
// cross. Lines are grouped into batches (consecutive line numbers); a group is
// this rank's segments of one batch at one stage (position along the line).
// The solve runs as a pipeline of tasks over the groups: the forward sweep of
// a group needs the carries of the previous stage of its batch, so while the
// next stage's rank works on batch k this rank already sweeps batch k + 1.
struct Lines {
  int stages = 0;
  bool jdir = false;
  // Local segments ordered by batch, stage, line.
  IntView1 b, fixed, start, count, dir, first, last;
  int n = 0;
  // One unit of work: the forward sweep of a group (the whole solve of the
  // segments that end their line), or the backward sweep of its other segments.
  struct Task {
    bool backward = false;
    int seg0 = 0, seg1 = 0;    // local segments [seg0, seg1)
    std::vector<int> in, out;  // carry messages received / sent (indices into msgs)
  };
  // Carries (NVAR + 1 values per segment) from the segments of one task to
  // those of another, matched in order; `peer` is the other rank (this rank for
  // a copy between pieces of this rank).
  struct Msg {
    int peer = 0, tag = 0;
    bool sends = false, receives = false;  // this rank's side(s)
    std::vector<int> send_seg, recv_seg;   // local segments
  };
  std::vector<Task> tasks;  // in priority order (batch, forward stages, backward stages)
  std::vector<Msg> msgs;
  // Carries per local segment, device and host (a mirror: the same view on host).
  Kokkos::View<Real*, Layout, MemSpace> cin, cout;
  Kokkos::View<Real*, Layout, MemSpace>::HostMirror cin_h, cout_h;
};

}  // namespace

struct HaloPlan {
  int rank = 0;
  int level = 0;  // multigrid level (phase timers)
  Phase conn, icut, jcut;
  // The donors of the i-cuts (and j-cuts) are no ghosts that an earlier phase
  // fills, so their messages go out with the connections', in one round.
  bool one_round_icut = false, one_round_jcut = false;
  Lines ilines, jlines;
  // Position of each local wall face (face-list order) in the wall face list
  // of the undivided grid, and that list's length.
  std::vector<int> wall_key;
  int wall_total = 0;
};

namespace {

struct PieceGeom {
  int ni, nj, i0, j0;  // at this level
};

// Pieces and original segments at multigrid level `lev` (indices halved lev times).
std::vector<PieceGeom> level_pieces(const mesh::Partition& p, int lev) {
  std::vector<PieceGeom> v;
  for (auto& pc : p.pieces)
    v.push_back({(pc.i1 - pc.i0) >> lev, (pc.j1 - pc.j0) >> lev, pc.i0 >> lev, pc.j0 >> lev});
  return v;
}

int piece_index(const mesh::Partition& p, int b, int pi, int pj) {
  int first = 0;
  for (int k = 0; k < b; ++k) first += p.px[k] * p.py[k];
  return first + pj * p.px[b] + pi;
}

// Piece of block b holding cell t along side s (level `lev` indices).
int side_piece(const mesh::Partition& p, const mesh::Block& blk, int b, int side, int t, int lev) {
  const int ni = blk.ni >> lev, nj = blk.nj >> lev;
  const int i = side == 0 ? 0 : side == 1 ? ni - 1 : t;
  const int j = side == 2 ? 0 : side == 3 ? nj - 1 : t;
  return p.piece_at(b, i << lev, j << lev);
}

struct Pair {
  CellRef ghost, donor;
  int swap;
};

Phase make_phase(const std::vector<Pair>& pairs, const mesh::Partition& p, int me) {
  // Pairs keep their global order inside each peer's list on both sides.
  std::map<int, std::vector<const Pair*>> out, in;
  for (auto& q : pairs) {
    const int gr = p.pieces[q.ghost.piece].rank, dr = p.pieces[q.donor.piece].rank;
    if (dr == me) out[gr].push_back(&q);
    if (gr == me) in[dr].push_back(&q);
  }
  Phase ph;
  std::vector<int> peers;
  for (auto& [r, v] : out) peers.push_back(r);
  for (auto& [r, v] : in)
    if (!out.count(r)) peers.push_back(r);
  std::sort(peers.begin(), peers.end());
  ph.peers = peers;
  std::vector<int> sb, sj, si, rb, rj, ri, rs;
  ph.send_off.push_back(0);
  ph.recv_off.push_back(0);
  for (int r : peers) {
    for (auto* q : out[r]) {
      sb.push_back(p.pieces[q->donor.piece].local), sj.push_back(q->donor.j),
          si.push_back(q->donor.i);
    }
    for (auto* q : in[r]) {
      rb.push_back(p.pieces[q->ghost.piece].local), rj.push_back(q->ghost.j),
          ri.push_back(q->ghost.i);
      rs.push_back(q->swap);
    }
    ph.send_off.push_back(static_cast<int>(sb.size()));
    ph.recv_off.push_back(static_cast<int>(rb.size()));
  }
  ph.nsend = static_cast<int>(sb.size());
  ph.nrecv = static_cast<int>(rb.size());
  ph.sb = upload("halo_sb", sb), ph.sj = upload("halo_sj", sj), ph.si = upload("halo_si", si);
  ph.rb = upload("halo_rb", rb), ph.rj = upload("halo_rj", rj), ph.ri = upload("halo_ri", ri);
  ph.rswap = upload("halo_rswap", rs);
  ph.sbuf = RealBuf("halo_send", std::max(1, ph.nsend * kMaxVals));
  ph.rbuf = RealBuf("halo_recv", std::max(1, ph.nrecv * kMaxVals));
  return ph;
}

struct Seg {
  int piece, fixed, start, count, dir;
};

// Batches of the lines of one direction: enough cells per part that a task
// outweighs its launch and message, at most kMaxLineBatches (the same on every
// rank: from the undivided lines).
constexpr int kMaxLineBatches = 16;
constexpr long kLineBatchCells = 1024;

int line_batches(const std::vector<std::vector<Seg>>& lines) {
  long cells = 0, parts = 0;
  for (auto& l : lines)
    for (auto& g : l) cells += g.count, ++parts;
  if (lines.empty() || parts == 0) return 1;
  const long per_part_line = cells / parts;  // average part length
  long nb = static_cast<long>(lines.size()) * per_part_line / kLineBatchCells;
  int cap = kMaxLineBatches;
  if (const char* e = std::getenv("OSPREY_LINE_BATCHES")) cap = std::max(1, std::atoi(e));
  nb = std::min<long>(std::min<long>(nb, cap), static_cast<long>(lines.size()));
  return static_cast<int>(std::max<long>(nb, 1));
}

Lines make_lines(const std::vector<std::vector<Seg>>& lines, const mesh::Partition& p, int me,
                 bool jdir) {
  Lines L;
  L.jdir = jdir;
  for (auto& l : lines) L.stages = std::max(L.stages, static_cast<int>(l.size()));
  const int nl = static_cast<int>(lines.size());
  const int nbatch = line_batches(lines);
  auto batch_of = [&](int li) { return static_cast<int>(static_cast<long>(li) * nbatch / nl); };
  auto owner = [&](int li, int pos) { return p.pieces[lines[li][pos].piece].rank; };
  // Local segments by (batch, stage, line); the groups and their tasks.
  std::map<std::pair<int, int>, int> local;         // (line, pos) -> local segment
  std::map<std::pair<int, int>, int> ftask, btask;  // (batch, stage) -> task
  std::vector<int> b, fx, st, ct, dr, fi, la;
  std::vector<int> lo(nbatch + 1, nl);
  for (int li = nl - 1; li >= 0; --li) lo[batch_of(li)] = li;
  for (int k = nbatch - 1; k >= 0; --k) lo[k] = std::min(lo[k], lo[k + 1]);
  for (int k = 0; k < nbatch; ++k) {
    std::vector<Lines::Task> back;  // backward tasks of this batch, stage descending
    std::vector<int> back_stage;
    for (int s = 0; s < L.stages; ++s) {
      Lines::Task t;
      t.seg0 = static_cast<int>(b.size());
      bool any_inner = false;  // segments that do not end their line
      for (int li = lo[k]; li < lo[k + 1]; ++li) {
        const int len = static_cast<int>(lines[li].size());
        if (s >= len || owner(li, s) != me) continue;
        const Seg& g = lines[li][s];
        local[{li, s}] = static_cast<int>(b.size());
        b.push_back(p.pieces[g.piece].local), fx.push_back(g.fixed), st.push_back(g.start);
        ct.push_back(g.count), dr.push_back(g.dir), fi.push_back(s == 0);
        la.push_back(s + 1 == len);
        any_inner = any_inner || s + 1 < len;
      }
      t.seg1 = static_cast<int>(b.size());
      if (t.seg1 == t.seg0) continue;
      ftask[{k, s}] = static_cast<int>(L.tasks.size());
      L.tasks.push_back(t);
      if (any_inner) {
        Lines::Task bt = t;
        bt.backward = true;
        back.push_back(bt);
        back_stage.push_back(s);
      }
    }
    for (int q = static_cast<int>(back.size()) - 1; q >= 0; --q) {
      btask[{k, back_stage[q]}] = static_cast<int>(L.tasks.size());
      L.tasks.push_back(back[q]);
    }
  }
  L.n = static_cast<int>(b.size());
  L.b = upload("line_b", b), L.fixed = upload("line_fixed", fx), L.start = upload("line_start", st);
  L.count = upload("line_count", ct), L.dir = upload("line_dir", dr),
  L.first = upload("line_first", fi);
  L.last = upload("line_last", la);
  // Carry messages: one per (sending rank, receiving rank, batch, sending
  // stage, kind), kind 0 forward (c', d'), 1 backward from a segment that ends
  // its line (solved whole in its forward task), 2 backward from a backward task.
  std::map<std::tuple<int, int, int, int, int>, int> msg_of;
  auto add = [&](int li, int from, int to, int kind) {
    const int rf = owner(li, from), rt = owner(li, to);
    if (rf != me && rt != me) return;
    const int k = batch_of(li);
    const auto key = std::make_tuple(rf, rt, k, from, kind);
    auto it = msg_of.find(key);
    if (it == msg_of.end()) {
      Lines::Msg m;
      m.peer = rf == me ? rt : rf;
      m.tag = 100 + 3 * (k * L.stages + from) + kind;
      m.sends = rf == me;
      m.receives = rt == me;
      const int id = static_cast<int>(L.msgs.size());
      L.msgs.push_back(m);
      it = msg_of.emplace(key, id).first;
      if (m.sends) L.tasks[kind == 2 ? btask.at({k, from}) : ftask.at({k, from})].out.push_back(id);
      if (m.receives) L.tasks[kind == 0 ? ftask.at({k, to}) : btask.at({k, to})].in.push_back(id);
    }
    Lines::Msg& m = L.msgs[it->second];
    if (m.sends) m.send_seg.push_back(local.at({li, from}));
    if (m.receives) m.recv_seg.push_back(local.at({li, to}));
  };
  for (int li = 0; li < nl; ++li) {
    const int len = static_cast<int>(lines[li].size());
    for (int s = 0; s + 1 < len; ++s) {
      add(li, s, s + 1, 0);
      add(li, s + 1, s, s + 2 == len ? 1 : 2);
    }
  }
  const size_t nc = static_cast<size_t>(std::max(1, L.n * (NVAR + 1)));
  L.cin = Kokkos::View<Real*, Layout, MemSpace>("line_cin", nc);
  L.cout = Kokkos::View<Real*, Layout, MemSpace>("line_cout", nc);
  L.cin_h = Kokkos::create_mirror_view(L.cin);
  L.cout_h = Kokkos::create_mirror_view(L.cout);
  return L;
}

#ifdef OSPREY_HAVE_MPI
constexpr bool kHostAccessible = Kokkos::SpaceAccessibility<HostSpace, MemSpace>::accessible;
// Whether the MPI library moves device memory itself: Open MPI's extension
// says so at compile time (MPIX_CUDA_AWARE_SUPPORT, MPIX_ROCM_AWARE_SUPPORT)
// and at run time (the library found at start may differ from the headers'
// build: MPIX_Query_*_support).
bool library_gpu_aware() {
#if defined(KOKKOS_ENABLE_CUDA) && defined(MPIX_CUDA_AWARE_SUPPORT) && MPIX_CUDA_AWARE_SUPPORT
  return MPIX_Query_cuda_support() == 1;
#elif defined(KOKKOS_ENABLE_HIP) && defined(MPIX_ROCM_AWARE_SUPPORT) && MPIX_ROCM_AWARE_SUPPORT
  return MPIX_Query_rocm_support() == 1;
#else
  return false;
#endif
}

// GPU-aware MPI: device buffers go to MPI directly. The library's own answer
// unless OSPREY_GPU_AWARE_MPI says otherwise (1: on, 0: off; for libraries
// without the query, e.g. MPICH or Cray MPICH built for GPUs).
bool gpu_aware() {
  static const bool on = [] {
    const char* e = std::getenv("OSPREY_GPU_AWARE_MPI");
    if (e && *e) {
      if ((e[0] != '0' && e[0] != '1') || e[1] != '\0')
        throw InputError("OSPREY_GPU_AWARE_MPI='" + std::string(e) + "': expected 0 or 1");
      return e[0] == '1';
    }
    return library_gpu_aware();
  }();
  return on;
}
#endif

// A started move of one phase's packed send buffer to its receive buffer.
struct Transfer {
#ifdef OSPREY_HAVE_MPI
  std::vector<MPI_Request> req;
#endif
  HostReal hs, hr;  // host copies where device buffers do not go to MPI
};

// Posts the messages of one phase (tag: the phase) and copies the parts
// between pieces of this rank.
void post_buffers(const Phase& ph, int nval, const RealBuf& sbuf, const RealBuf& rbuf, int me,
                  int tag, Transfer& t) {
#ifdef OSPREY_HAVE_MPI
  const bool direct = kHostAccessible || gpu_aware();
  Real* sp = sbuf.data();
  Real* rp = rbuf.data();
  if (!direct) {
    t.hs = Kokkos::create_mirror_view_and_copy(HostSpace(), sbuf);
    t.hr = Kokkos::create_mirror_view(rbuf);
    sp = t.hs.data(), rp = t.hr.data();
  }
  const MPI_Comm c = par::comm();
  for (size_t k = 0; k < ph.peers.size(); ++k) {
    const int r = ph.peers[k];
    const int ns = (ph.send_off[k + 1] - ph.send_off[k]) * nval;
    const int nr = (ph.recv_off[k + 1] - ph.recv_off[k]) * nval;
    Real* s = sp + static_cast<size_t>(ph.send_off[k]) * nval;
    Real* d = rp + static_cast<size_t>(ph.recv_off[k]) * nval;
    if (r == me) {  // pieces of this rank: a copy in the buffers' space
      if (kHostAccessible || !direct) {
        std::copy(s, s + ns, d);
      } else {
        const size_t s0 = static_cast<size_t>(ph.send_off[k]) * nval;
        const size_t r0 = static_cast<size_t>(ph.recv_off[k]) * nval;
        Kokkos::deep_copy(Kokkos::subview(rbuf, std::make_pair(r0, r0 + nr)),
                          Kokkos::subview(sbuf, std::make_pair(s0, s0 + ns)));
      }
      continue;
    }
    if (nr > 0) {
      t.req.emplace_back();
      MPI_Irecv(d, nr, MPI_DOUBLE, r, tag, c, &t.req.back());
    }
    if (ns > 0) {
      t.req.emplace_back();
      MPI_Isend(s, ns, MPI_DOUBLE, r, tag, c, &t.req.back());
    }
  }
#else
  (void)ph, (void)nval, (void)me, (void)tag, (void)t;
  Kokkos::deep_copy(rbuf, sbuf);
#endif
}

// Waits for the messages of post_buffers; the receive buffer is then complete.
void complete_buffers(const RealBuf& rbuf, Transfer& t, int level) {
#ifdef OSPREY_HAVE_MPI
  {
    prof::Scope timer("halo_wait", level);
    // No requests (every piece on this rank): no MPI call, which a thread
    // other than the main one may not make (host_partitions.hpp).
    if (!t.req.empty())
      MPI_Waitall(static_cast<int>(t.req.size()), t.req.data(), MPI_STATUSES_IGNORE);
  }
  if (t.hr.data()) Kokkos::deep_copy(rbuf, t.hr);
#else
  (void)rbuf, (void)t, (void)level;
#endif
}

// Moves the packed send buffer to the receive buffer through MPI (self: a copy).
void exchange_buffers(const Phase& ph, int nval, const RealBuf& sbuf, const RealBuf& rbuf, int me,
                      int level) {
  Transfer t;
  post_buffers(ph, nval, sbuf, rbuf, me, 71, t);
  complete_buffers(rbuf, t, level);
}

// Donor cells of a phase into its send buffer, and the receive buffer into the ghosts.
void pack_field(const Phase& ph, const Field4& w, int nvar) {
  const RealBuf sbuf = ph.sbuf;
  const IntView1 sb = ph.sb, sj = ph.sj, si = ph.si;
  for_each_index(
      "halo_pack", ph.nsend, KOKKOS_LAMBDA(int k) {
        for (int v = 0; v < nvar; ++v) sbuf(k * nvar + v) = w(sb(k), v, sj(k), si(k));
      });
  Kokkos::fence();
}
void unpack_field(const Phase& ph, const Field4& w, int nvar) {
  const RealBuf rbuf = ph.rbuf;
  const IntView1 rb = ph.rb, rj = ph.rj, ri = ph.ri;
  for_each_index(
      "halo_unpack", ph.nrecv, KOKKOS_LAMBDA(int k) {
        for (int v = 0; v < nvar; ++v) w(rb(k), v, rj(k), ri(k)) = rbuf(k * nvar + v);
      });
  Kokkos::fence();
}

// One phase for a cell field of nvar variables.
void phase_field(const Phase& ph, const Field4& w, int nvar, int me, int level) {
  if (ph.peers.empty()) return;
  pack_field(ph, w, nvar);
  exchange_buffers(ph, nvar, ph.sbuf, ph.rbuf, me, level);
  unpack_field(ph, w, nvar);
}

// One phase for the ghost geometry: volume, centroid and the two cell direction
// vectors (swapped where an I side meets a J side, as donor_ghosts does).
void phase_geometry(const Phase& ph, const Geometry& g, int me, int level) {
  if (ph.peers.empty()) return;
  constexpr int NV = kMaxVals;
  const RealBuf sbuf = ph.sbuf, rbuf = ph.rbuf;
  const IntView1 sb = ph.sb, sj = ph.sj, si = ph.si, rb = ph.rb, rj = ph.rj, ri = ph.ri,
                 sw = ph.rswap;
  const Field3 vol = g.vol;
  const Field4 xc = g.xc, sic = g.sic, sjc = g.sjc;
  for_each_index(
      "halo_pack_geometry", ph.nsend, KOKKOS_LAMBDA(int k) {
        const int b = sb(k), j = sj(k), i = si(k);
        Real* o = &sbuf(k * NV);
        o[0] = vol(b, j, i);
        for (int c = 0; c < 2; ++c) {
          o[1 + c] = xc(b, c, j, i);
          o[3 + c] = sic(b, c, j, i);
          o[5 + c] = sjc(b, c, j, i);
        }
      });
  Kokkos::fence();
  exchange_buffers(ph, NV, sbuf, rbuf, me, level);
  for_each_index(
      "halo_unpack_geometry", ph.nrecv, KOKKOS_LAMBDA(int k) {
        const int b = rb(k), j = rj(k), i = ri(k);
        const Real* o = &rbuf(k * NV);
        const bool s = sw(k) != 0;
        vol(b, j, i) = o[0];
        for (int c = 0; c < 2; ++c) {
          xc(b, c, j, i) = o[1 + c];
          sic(b, c, j, i) = s ? o[5 + c] : o[3 + c];
          sjc(b, c, j, i) = s ? o[3 + c] : o[5 + c];
        }
      });
  Kokkos::fence();
}

// One part of a line: cell k is (b, fixed, start + dir k) along j (JDir) or
// (b, start + dir k, fixed) along i. Read once per part, so the sweeps below
// run on loop-invariant scalars.
struct LinePart {
  int b, fixed, start, dir, n;
  template <bool JDir>
  KOKKOS_INLINE_FUNCTION void at(int k, int& j, int& i) const {
    const int r = start + dir * k;
    if (JDir)
      j = r, i = fixed;
    else
      j = fixed, i = r;
  }
};

// Forward Thomas sweep over one part of a line, continuing from the carry
// (cprev, dprev) of the part before: solve_line's recursion (time_step.cpp),
// with the line's ends where the part holds them (`f`, `l`).
template <bool JDir>
KOKKOS_INLINE_FUNCTION void forward_part(const SmoothingParams& s, const LinePart& p, bool f,
                                         bool l, const Field4& res, const Field4& dprime,
                                         const Field3& cprime, const Field3& lam_this,
                                         const Field3& lam_other, Real& cprev, Real dprev[NVAR]) {
  const int b = p.b, n = p.n;
  for (int k = 0; k < n; ++k) {
    int j, i;
    p.at<JDir>(k, j, i);
    const Real e = smooth_eps(s, lam_this(b, j, i), lam_other(b, j, i));
    const Real lo = (k > 0 || !f) ? -e : 0.0, up = (k < n - 1 || !l) ? -e : 0.0;
    const Real diag = 1.0 - lo - up;
    const Real m = diag - lo * cprev;
    const Real c = up / m;
    cprime(b, j, i) = c;
    for (int v = 0; v < NVAR; ++v) {
      const Real d = (res(b, v, j, i) - lo * dprev[v]) / m;
      dprime(b, v, j, i) = d;
      dprev[v] = d;
    }
    cprev = c;
  }
}

// Back substitution over one part, from the first value `next` of the part after.
template <bool JDir>
KOKKOS_INLINE_FUNCTION void backward_part(const LinePart& p, const Field4& res,
                                          const Field4& dprime, const Field3& cprime,
                                          Real next[NVAR]) {
  const int b = p.b;
  for (int k = p.n - 1; k >= 0; --k) {
    int j, i;
    p.at<JDir>(k, j, i);
    const Real c = cprime(b, j, i);
    for (int v = 0; v < NVAR; ++v) {
      const Real x = dprime(b, v, j, i) - c * next[v];
      res(b, v, j, i) = x;
      next[v] = x;
    }
  }
}

// The local segments of a direction (device views, by local segment index).
struct LineSegments {
  IntView1 b, fixed, start, dir, count, first, last;
  KOKKOS_INLINE_FUNCTION LinePart part(int sg) const {
    return {b(sg), fixed(sg), start(sg), dir(sg), count(sg)};
  }
};

// The forward sweep of a task's segments from their carries; a segment that
// ends its line is then swept back at once (its carry out is its first value).
template <bool JDir>
struct LineForward {
  SmoothingParams s;
  LineSegments seg;
  Field4 res, dprime;
  Field3 cprime, lam_this, lam_other;
  Kokkos::View<Real*, Layout, MemSpace> cin, cout;
  static constexpr int NC = NVAR + 1;
  KOKKOS_INLINE_FUNCTION void operator()(int sg) const {
    const LinePart p = seg.part(sg);
    const bool f = seg.first(sg) != 0, l = seg.last(sg) != 0;
    Real cprev = f ? 0.0 : cin(sg * NC);
    Real d[NVAR];
    for (int v = 0; v < NVAR; ++v) d[v] = f ? 0.0 : cin(sg * NC + 1 + v);
    forward_part<JDir>(s, p, f, l, res, dprime, cprime, lam_this, lam_other, cprev, d);
    if (!l) {
      cout(sg * NC) = cprev;
      for (int v = 0; v < NVAR; ++v) cout(sg * NC + 1 + v) = d[v];
      return;
    }
    for (int v = 0; v < NVAR; ++v) d[v] = 0.0;
    backward_part<JDir>(p, res, dprime, cprime, d);
    for (int v = 0; v < NVAR; ++v) cout(sg * NC + 1 + v) = d[v];
  }
};

// Back substitution of a task's segments that do not end their line, from the
// first value of the next part.
template <bool JDir>
struct LineBackward {
  LineSegments seg;
  Field4 res, dprime;
  Field3 cprime;
  Kokkos::View<Real*, Layout, MemSpace> cin, cout;
  static constexpr int NC = NVAR + 1;
  KOKKOS_INLINE_FUNCTION void operator()(int sg) const {
    if (seg.last(sg) != 0) return;
    Real next[NVAR];
    for (int v = 0; v < NVAR; ++v) next[v] = cin(sg * NC + 1 + v);
    backward_part<JDir>(seg.part(sg), res, dprime, cprime, next);
    for (int v = 0; v < NVAR; ++v) cout(sg * NC + 1 + v) = next[v];
  }
};

// Runs the tasks of L, each as soon as its carries are there (in priority
// order among those ready), sending its own carries on at once. `fwd` and
// `bwd` are the forward and backward functors of the line system (indexed by
// local segment), which read and write the carries cin / cout of L (NVAR + 1
// values per segment: c' and d', or the first value of the part after).
template <class Fwd, class Bwd>
void run_line_tasks(const Lines& L, const Fwd& fwd, const Bwd& bwd, const char* fname,
                    const char* bname, int me, int level) {
  if (L.tasks.empty()) return;
  prof::Scope timer(L.jdir ? "lines_j" : "lines_i", level);
  constexpr int NC = NVAR + 1;
  const size_t nm = L.msgs.size();
  std::vector<std::vector<Real>> buf(nm);
  std::vector<char> arrived(nm, 0);
#ifdef OSPREY_HAVE_MPI
  std::vector<MPI_Request> recv(nm, MPI_REQUEST_NULL), sent;
  for (size_t m = 0; m < nm; ++m) {
    const Lines::Msg& g = L.msgs[m];
    if (!g.receives || g.peer == me) continue;
    buf[m].resize(g.recv_seg.size() * NC);
    MPI_Irecv(buf[m].data(), static_cast<int>(buf[m].size()), MPI_DOUBLE, g.peer, g.tag,
              par::comm(), &recv[m]);
  }
  auto ready = [&](const Lines::Task& t) {
    for (int m : t.in) {
      if (arrived[m]) continue;
      if (L.msgs[m].peer == me) return false;
      int flag = 0;
      MPI_Test(&recv[m], &flag, MPI_STATUS_IGNORE);
      if (!flag) return false;
      arrived[m] = 1;
    }
    return true;
  };
#else
  auto ready = [&](const Lines::Task& t) {
    for (int m : t.in)
      if (!arrived[m]) return false;
    return true;
  };
#endif
  auto run = [&](const Lines::Task& t) {
    for (int m : t.in) {
      const Lines::Msg& g = L.msgs[m];
      for (size_t q = 0; q < g.recv_seg.size(); ++q)
        for (int v = 0; v < NC; ++v) L.cin_h(g.recv_seg[q] * NC + v) = buf[m][q * NC + v];
    }
    if (!t.in.empty()) Kokkos::deep_copy(L.cin, L.cin_h);
    const auto range = index_policy(t.seg0, t.seg1);
    prof::Scope tk(t.backward ? "line_kernel_b" : "line_kernel_f", level);
    if (t.backward)
      Kokkos::parallel_for(bname, range, bwd);
    else
      Kokkos::parallel_for(fname, range, fwd);
    tk.stop();
    if (t.out.empty()) return;
    Kokkos::deep_copy(L.cout_h, L.cout);  // fences
    for (int m : t.out) {
      const Lines::Msg& g = L.msgs[m];
      buf[m].resize(g.send_seg.size() * NC);
      for (size_t q = 0; q < g.send_seg.size(); ++q)
        for (int v = 0; v < NC; ++v) buf[m][q * NC + v] = L.cout_h(g.send_seg[q] * NC + v);
      if (g.peer == me) {
        arrived[m] = 1;
        continue;
      }
#ifdef OSPREY_HAVE_MPI
      sent.emplace_back();
      MPI_Isend(buf[m].data(), static_cast<int>(buf[m].size()), MPI_DOUBLE, g.peer, g.tag,
                par::comm(), &sent.back());
#endif
    }
  };
  std::vector<char> done(L.tasks.size(), 0);
  size_t left = L.tasks.size(), first_open = 0;
  while (left > 0) {
    while (done[first_open]) ++first_open;
    bool ran = false;
    for (size_t t = first_open; t < L.tasks.size() && !ran; ++t) {
      if (done[t] || !ready(L.tasks[t])) continue;
      run(L.tasks[t]);
      done[t] = 1, --left, ran = true;
    }
    if (ran) continue;
#ifdef OSPREY_HAVE_MPI
    // Nothing ready: wait for any carry (the pipeline guarantees progress).
    prof::Scope wait("line_carry_wait", level);
    int idx = MPI_UNDEFINED;
    MPI_Waitany(static_cast<int>(nm), recv.data(), &idx, MPI_STATUS_IGNORE);
    if (idx == MPI_UNDEFINED) throw std::logic_error("solve_lines: no task can run");
    arrived[idx] = 1;
#else
    throw std::logic_error("solve_lines: no task can run");
#endif
  }
#ifdef OSPREY_HAVE_MPI
  MPI_Waitall(static_cast<int>(sent.size()), sent.data(), MPI_STATUSES_IGNORE);
#endif
  Kokkos::fence();
}

}  // namespace

Decomposition::Decomposition(const mesh::Grid& g, int ranks, int rank_, int multiple)
    : global(g), part(mesh::partition_grid(g, ranks, multiple)), rank(rank_) {
  local = mesh::local_grid(g, part, rank);
  if (local.blocks.empty())
    throw InputError("decomposition over " + std::to_string(ranks) + " ranks leaves rank " +
                     std::to_string(rank) + " without cells: " + part.describe());
}

void attach_halo(Geometry& g, const std::shared_ptr<const Decomposition>& d, int lev) {
  const mesh::Partition& p = d->part;
  const mesh::Grid& G = d->global;
  const int me = d->rank;
  const auto pg = level_pieces(p, lev);
  auto plan = std::make_shared<HaloPlan>();
  plan->rank = me;
  plan->level = lev;
  // Phase A: the original connections, cell by cell, as make_boundaries lists them.
  std::vector<Pair> conn_pairs;
  {
    std::vector<Pair> pairs;
    for (size_t b = 0; b < G.blocks.size(); ++b)
      for (auto& seg : G.blocks[b].segments) {
        if (seg.type != mesh::BcType::Connection) continue;
        const int begin = seg.begin >> lev, end = seg.end >> lev, dbeg = seg.donor_begin >> lev;
        const int n = end - begin, side = static_cast<int>(seg.side),
                  ds = static_cast<int>(seg.donor_side);
        for (int k = 0; k < n; ++k) {
          const int t = begin + k, dt = seg.reversed ? dbeg + n - 1 - k : dbeg + k;
          const int P = side_piece(p, G.blocks[b], static_cast<int>(b), side, t, lev);
          const int Q = side_piece(p, G.blocks[seg.donor_block], seg.donor_block, ds, dt, lev);
          const int tp = t - (is_i_side(side) ? pg[P].j0 : pg[P].i0);
          const int tq = dt - (is_i_side(ds) ? pg[Q].j0 : pg[Q].i0);
          for (int l = 0; l < NG; ++l) {
            Pair q;
            q.ghost.piece = P, q.donor.piece = Q;
            ghost_cell(side, tp, l, pg[P].ni, pg[P].nj, q.ghost.j, q.ghost.i);
            interior_cell(ds, tq, l, pg[Q].ni, pg[Q].nj, q.donor.j, q.donor.i);
            q.swap = is_i_side(side) != is_i_side(ds);
            pairs.push_back(q);
          }
        }
      }
    plan->conn = make_phase(pairs, p, me);
    conn_pairs = std::move(pairs);
  }
  // Phases B1 / B2: the cuts inside each block.
  {
    std::vector<Pair> pi_pairs, pj_pairs;
    for (size_t P = 0; P < p.pieces.size(); ++P) {
      const mesh::Piece& pc = p.pieces[P];
      const int b = pc.block, px = p.px[b], py = p.py[b];
      const int ni = pg[P].ni, nj = pg[P].nj;
      const int jlo = pc.pj == 0 ? -NG : 0, jhi = pc.pj == py - 1 ? nj + NG : nj;
      for (int dirn = -1; dirn <= 1; dirn += 2) {
        const int qi = pc.pi + dirn;
        if (qi < 0 || qi >= px) continue;
        const int Q = piece_index(p, b, qi, pc.pj);
        for (int j = jlo; j < jhi; ++j)
          for (int l = 0; l < NG; ++l) {
            Pair q;
            q.ghost = {static_cast<int>(P), j, dirn > 0 ? ni + l : -1 - l};
            q.donor = {Q, j, dirn > 0 ? l : pg[Q].ni - 1 - l};
            q.swap = 0;
            pi_pairs.push_back(q);
          }
      }
      for (int dirn = -1; dirn <= 1; dirn += 2) {
        const int qj = pc.pj + dirn;
        if (qj < 0 || qj >= py) continue;
        const int R = piece_index(p, b, pc.pi, qj);
        for (int i = -NG; i < ni + NG; ++i)
          for (int l = 0; l < NG; ++l) {
            Pair q;
            q.ghost = {static_cast<int>(P), dirn > 0 ? nj + l : -1 - l, i};
            q.donor = {R, dirn > 0 ? l : pg[R].nj - 1 - l, i};
            q.swap = 0;
            pj_pairs.push_back(q);
          }
      }
    }
    plan->icut = make_phase(pi_pairs, p, me);
    plan->jcut = make_phase(pj_pairs, p, me);
    // Dependencies between the phases, over all pieces (every rank decides alike).
    std::set<std::tuple<int, int, int>> filled;
    auto fill = [&](const std::vector<Pair>& v) {
      for (auto& q : v) filled.insert({q.ghost.piece, q.ghost.j, q.ghost.i});
    };
    auto independent = [&](const std::vector<Pair>& v) {
      for (auto& q : v)
        if (filled.count({q.donor.piece, q.donor.j, q.donor.i})) return false;
      return true;
    };
    fill(conn_pairs);
    plan->one_round_icut = independent(pi_pairs);
    fill(pi_pairs);
    plan->one_round_jcut = plan->one_round_icut && independent(pj_pairs);
  }
  // Lines of the residual smoothing, as smooth_residual runs them on the whole grid.
  {
    std::vector<std::vector<Seg>> il, jl;
    for (size_t b = 0; b < G.blocks.size(); ++b) {
      const int B = static_cast<int>(b), ni = G.blocks[b].ni >> lev, nj = G.blocks[b].nj >> lev;
      for (int j = 0; j < nj; ++j) {
        std::vector<Seg> line;
        const int pj = p.pieces[p.piece_at(B, 0, j << lev)].pj;
        for (int pi = 0; pi < p.px[b]; ++pi) {
          const int P = piece_index(p, B, pi, pj);
          line.push_back({P, j - pg[P].j0, 0, pg[P].ni, 1});
        }
        il.push_back(line);
      }
      // Partner columns across JMin-JMin connections (make_boundaries' jline map).
      std::vector<int> pb(ni, -1), pcol(ni, -1);
      for (auto& seg : G.blocks[b].segments) {
        if (seg.type != mesh::BcType::Connection || seg.side != mesh::Side::JMin ||
            seg.donor_side != mesh::Side::JMin)
          continue;
        const int begin = seg.begin >> lev, end = seg.end >> lev, dbeg = seg.donor_begin >> lev;
        const int n = end - begin;
        for (int k = 0; k < n; ++k) {
          pb[begin + k] = seg.donor_block;
          pcol[begin + k] = seg.reversed ? dbeg + n - 1 - k : dbeg + k;
        }
      }
      auto column = [&](int blk, int i, bool down, std::vector<Seg>& line) {
        const int pi = p.pieces[p.piece_at(blk, i << lev, 0)].pi;
        const int py = p.py[blk];
        for (int k = 0; k < py; ++k) {
          const int P = piece_index(p, blk, pi, down ? py - 1 - k : k);
          line.push_back({P, i - pg[P].i0, down ? pg[P].nj - 1 : 0, pg[P].nj, down ? -1 : 1});
        }
      };
      for (int i = 0; i < ni; ++i) {
        const int d = pb[i], c = pcol[i];
        std::vector<Seg> line;
        if (d < 0) {
          column(B, i, false, line);
        } else if (B < d || (B == d && i < c)) {
          // The joined line: down the partner column from its far end, then up this one.
          column(d, c, true, line);
          column(B, i, false, line);
        } else {
          continue;
        }
        jl.push_back(line);
      }
    }
    plan->ilines = make_lines(il, p, me, false);
    plan->jlines = make_lines(jl, p, me, true);
  }
  // Wall faces: the undivided list runs over blocks, their wall segments, cells.
  {
    std::vector<std::vector<int>> offset(G.blocks.size());
    int total = 0;
    for (size_t b = 0; b < G.blocks.size(); ++b)
      for (auto& seg : G.blocks[b].segments) {
        offset[b].push_back(total);
        if (seg.type == mesh::BcType::Wall) total += (seg.end - seg.begin) >> lev;
      }
    plan->wall_total = total;
    for (size_t P = 0; P < p.pieces.size(); ++P) {
      const mesh::Piece& pc = p.pieces[P];
      if (pc.rank != me) continue;
      const mesh::Block& lb = d->local.blocks[pc.local];
      for (auto& ls : lb.segments) {
        if (ls.type != mesh::BcType::Wall || ls.name == mesh::halo_segment_name()) continue;
        const bool iside = ls.side == mesh::Side::IMin || ls.side == mesh::Side::IMax;
        const int off = iside ? pg[P].j0 : pg[P].i0;
        for (int t = ls.begin >> lev; t < (ls.end >> lev); ++t) {
          const int tg = t + off;
          const auto& segs = G.blocks[pc.block].segments;
          for (size_t so = 0; so < segs.size(); ++so)
            if (segs[so].type == mesh::BcType::Wall && segs[so].side == ls.side &&
                (segs[so].begin >> lev) <= tg && tg < (segs[so].end >> lev))
              plan->wall_key.push_back(offset[pc.block][so] + tg - (segs[so].begin >> lev));
        }
      }
    }
  }
  g.halo = plan;
  // Ghost geometry across the halos: connections, then the local rules (mirror
  // images, corners) with complete inputs, then the cuts.
  phase_geometry(plan->conn, g, me, lev);
  fill_ghost_geometry(g);
  phase_geometry(plan->icut, g, me, lev);
  phase_geometry(plan->jcut, g, me, lev);
}

void halo_exchange(const Geometry& g, const Field4& w, int nvar, Corners corners) {
  if (!g.halo) return;
  const HaloPlan& h = *g.halo;
  prof::Scope t("halo_exchange", h.level);
  Kokkos::fence();
  auto corner_rule = [&] {
    if (corners == Corners::Copy)
      fill_scalar_corners(g, w);
    else
      fill_corner_ghosts(g, w, nvar);
  };
  if (!h.one_round_icut) {
    phase_field(h.conn, w, nvar, h.rank, h.level);
    corner_rule();
    phase_field(h.icut, w, nvar, h.rank, h.level);
    phase_field(h.jcut, w, nvar, h.rank, h.level);
    return;
  }
  // One round of messages; the ghosts are written in the order of the phases
  // (the corner rule after the connections, the cuts over its corners).
  const bool with_j = h.one_round_jcut;
  Transfer ta, tb, tc;
  pack_field(h.conn, w, nvar);
  pack_field(h.icut, w, nvar);
  if (with_j) pack_field(h.jcut, w, nvar);
  post_buffers(h.conn, nvar, h.conn.sbuf, h.conn.rbuf, h.rank, 71, ta);
  post_buffers(h.icut, nvar, h.icut.sbuf, h.icut.rbuf, h.rank, 73, tb);
  if (with_j) post_buffers(h.jcut, nvar, h.jcut.sbuf, h.jcut.rbuf, h.rank, 74, tc);
  complete_buffers(h.conn.rbuf, ta, h.level);
  unpack_field(h.conn, w, nvar);
  corner_rule();
  complete_buffers(h.icut.rbuf, tb, h.level);
  unpack_field(h.icut, w, nvar);
  if (with_j) {
    complete_buffers(h.jcut.rbuf, tc, h.level);
    unpack_field(h.jcut, w, nvar);
  } else {
    phase_field(h.jcut, w, nvar, h.rank, h.level);
  }
}

void halo_ordered_wall_sum(const Geometry& g,
                           const Kokkos::View<Real* [3], Layout, MemSpace>& terms, Real out[3]) {
  const HaloPlan& h = *g.halo;
  prof::Scope timer("wall_sum", h.level);
  auto t = Kokkos::create_mirror_view_and_copy(HostSpace(), terms);
  const int n = static_cast<int>(h.wall_key.size());
  if (static_cast<int>(t.extent(0)) != n)
    throw std::logic_error("halo_ordered_wall_sum: wall face list and plan differ");
  // Every rank's (key, three terms), then the serial sum in the global order.
  std::vector<Real> mine(4 * static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    mine[4 * k] = h.wall_key[k];
    for (int c = 0; c < 3; ++c) mine[4 * k + 1 + c] = t(k, c);
  }
  const std::vector<Real> all = par::all_gather(mine);
  std::vector<Real> ordered(3 * static_cast<size_t>(h.wall_total), 0.0);
  for (size_t k = 0; k + 3 < all.size(); k += 4) {
    const int key = static_cast<int>(all[k]);
    for (int c = 0; c < 3; ++c) ordered[3 * key + c] = all[k + 1 + c];
  }
  for (int c = 0; c < 3; ++c) out[c] = 0.0;
  for (int key = 0; key < h.wall_total; ++key)
    for (int c = 0; c < 3; ++c) out[c] += ordered[3 * key + c];
}

const std::vector<int>& halo_wall_keys(const Geometry& g) {
  return g.halo->wall_key;
}
int halo_wall_total(const Geometry& g) {
  return g.halo->wall_total;
}

namespace {

// The residual smoothing's tridiagonal systems along the lines of L.
void solve_lines(const Lines& L, const SmoothingParams& sp, const Field4& res, const Field4& dprime,
                 const Field3& cprime, const Field3& lam_this, const Field3& lam_other, int me,
                 int level) {
  const LineSegments seg{L.b, L.fixed, L.start, L.dir, L.count, L.first, L.last};
  if (L.jdir)
    run_line_tasks(
        L, LineForward<true>{sp, seg, res, dprime, cprime, lam_this, lam_other, L.cin, L.cout},
        LineBackward<true>{seg, res, dprime, cprime, L.cin, L.cout},
        "residual_smoothing_lines_forward_j", "residual_smoothing_lines_backward_j", me, level);
  else
    run_line_tasks(
        L, LineForward<false>{sp, seg, res, dprime, cprime, lam_this, lam_other, L.cin, L.cout},
        LineBackward<false>{seg, res, dprime, cprime, L.cin, L.cout},
        "residual_smoothing_lines_forward_i", "residual_smoothing_lines_backward_i", me, level);
}

}  // namespace

namespace {

// The Spalart-Allmaras backward-Euler system (turbulence.cpp,
// sa_implicit_update): diagonal vol / (ratio dt) + lhs_1, neighbours lhs_0 /
// lhs_2 along j and lhs_3 / lhs_4 along i; rhs -R on the j pass, D y on the
// i pass of the approximate factorisation.
struct SaSystem {
  Field4 nt, res, lhs, tmp;
  Field3 dt, vol;
  Real ratio;
  bool neg, adi;
  Real max_decrease;
  KOKKOS_INLINE_FUNCTION Real dia(int b, int j, int i) const {
    return vol(b, j, i) / (ratio * dt(b, j, i)) + lhs(b, 1, j, i);
  }
  // The solution x of cell (j, i): y of the j pass (tmp 2) before an i pass,
  // else the update of rho nu~ (sa_apply_update: limited and clipped at 0 for
  // the standard model).
  template <bool JDir>
  KOKKOS_INLINE_FUNCTION void store(int b, int j, int i, Real x) const {
    if (JDir && adi) {
      tmp(b, 2, j, i) = x;
      return;
    }
    nt(b, 0, j, i) = sa_apply_update(nt(b, 0, j, i), x, neg, max_decrease);
  }
};

// Back substitution of a part from the first value `x` of the part after.
template <bool JDir>
KOKKOS_INLINE_FUNCTION Real sa_backward_part(const SaSystem& s, const LinePart& p, Real x) {
  for (int k = p.n - 1; k >= 0; --k) {
    int j, i;
    p.at<JDir>(k, j, i);
    x = s.tmp(p.b, 1, j, i) - s.tmp(p.b, 0, j, i) * x;
    s.store<JDir>(p.b, j, i, x);
  }
  return x;
}

// The forward sweep of sa_implicit_update over a task's segments, in the
// order and arithmetic of the undivided line (a part walking down a column,
// dir = -1, the partner column of a joined line, has its neighbours swapped),
// then the back substitution of segments that end their line.
template <bool JDir>
struct SaLineForward {
  SaSystem s;
  LineSegments seg;
  Kokkos::View<Real*, Layout, MemSpace> cin, cout;
  static constexpr int NC = NVAR + 1;
  KOKKOS_INLINE_FUNCTION void operator()(int sg) const {
    const LinePart p = seg.part(sg);
    const bool f = seg.first(sg) != 0, l = seg.last(sg) != 0;
    Real cp = f ? 0.0 : cin(sg * NC), dp = f ? 0.0 : cin(sg * NC + 1);
    for (int k = 0; k < p.n; ++k) {
      int j, i;
      p.at<JDir>(k, j, i);
      const int b = p.b;
      Real a, c;
      if (JDir) {
        const Real lo = s.lhs(b, 0, j, i), hi = s.lhs(b, 2, j, i);
        a = p.dir > 0 ? lo : hi;
        c = p.dir > 0 ? hi : lo;
      } else {
        a = s.lhs(b, 3, j, i);
        c = s.lhs(b, 4, j, i);
      }
      if (f && k == 0) a = 0.0;
      if (l && k == p.n - 1) c = 0.0;
      const Real d = s.dia(b, j, i);
      const Real m = d - a * cp;
      cp = c / m;
      dp = ((JDir ? -s.res(b, 0, j, i) : d * s.tmp(b, 2, j, i)) - a * dp) / m;
      s.tmp(b, 0, j, i) = cp;
      s.tmp(b, 1, j, i) = dp;
    }
    if (!l) {
      cout(sg * NC) = cp;
      cout(sg * NC + 1) = dp;
      return;
    }
    cout(sg * NC + 1) = sa_backward_part<JDir>(s, p, 0.0);
  }
};

template <bool JDir>
struct SaLineBackward {
  SaSystem s;
  LineSegments seg;
  Kokkos::View<Real*, Layout, MemSpace> cin, cout;
  static constexpr int NC = NVAR + 1;
  KOKKOS_INLINE_FUNCTION void operator()(int sg) const {
    if (seg.last(sg) != 0) return;
    cout(sg * NC + 1) = sa_backward_part<JDir>(s, seg.part(sg), cin(sg * NC + 1));
  }
};

}  // namespace

void halo_sa_line_update(const Geometry& g, const Field4& nt, const Field4& res, const Field4& lhs,
                         const Field4& tmp, const Field3& dt, Real ratio, bool negative, bool adi,
                         Real max_decrease) {
  const HaloPlan& h = *g.halo;
  Kokkos::fence();
  const SaSystem s{nt, res, lhs, tmp, dt, g.vol, ratio, negative, adi, max_decrease};
  const Lines& J = h.jlines;
  const LineSegments sj{J.b, J.fixed, J.start, J.dir, J.count, J.first, J.last};
  run_line_tasks(J, SaLineForward<true>{s, sj, J.cin, J.cout},
                 SaLineBackward<true>{s, sj, J.cin, J.cout}, "sa_line_implicit_j_forward",
                 "sa_line_implicit_j_backward", h.rank, h.level);
  if (!adi) return;
  const Lines& I = h.ilines;
  const LineSegments si{I.b, I.fixed, I.start, I.dir, I.count, I.first, I.last};
  run_line_tasks(I, SaLineForward<false>{s, si, I.cin, I.cout},
                 SaLineBackward<false>{s, si, I.cin, I.cout}, "sa_line_implicit_i_forward",
                 "sa_line_implicit_i_backward", h.rank, h.level);
}

void halo_smooth_residual(const Geometry& g, const FlowFields& f, const SmoothingParams& sp) {
  const HaloPlan& h = *g.halo;
  Kokkos::fence();
  solve_lines(h.ilines, sp, f.res, f.tmp, f.scratch, f.lam_i, f.lam_j, h.rank, h.level);
  solve_lines(h.jlines, sp, f.res, f.tmp, f.scratch, f.lam_j, f.lam_i, h.rank, h.level);
}

}  // namespace osprey
