#include "driver/parallel_outputs.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/environment.hpp"
#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"

namespace osprey::driver {

namespace {

// The pieces of `rank` in Piece::local order (the order of its local blocks).
std::vector<const mesh::Piece*> pieces_of(const Decomposition& dc, int rank) {
  std::vector<const mesh::Piece*> v;
  for (const auto& pc : dc.part.pieces)
    if (pc.rank == rank) v.push_back(&pc);
  std::sort(v.begin(), v.end(), [](auto a, auto b) { return a->local < b->local; });
  return v;
}

}  // namespace

io::FileData gather_file_data(FlowSolver& s, const io::FileData& mine) {
  const Decomposition& dc = *s.decomposition();
  // This rank's pieces, one after the other: every cell field, then the nodes.
  std::vector<double> buf;
  for (const io::BlockData& k : mine.blocks) {
    for (const auto& [name, v] : k.cell_fields) buf.insert(buf.end(), v.begin(), v.end());
    buf.insert(buf.end(), k.x.begin(), k.x.end());
    buf.insert(buf.end(), k.y.begin(), k.y.end());
  }
  std::vector<int> counts;
  const std::vector<double> all = par::gather_to_root(buf, &counts);
  io::FileData out;
  if (!par::root()) return out;
  if (mine.blocks.empty())
    throw std::logic_error("gather_file_data: rank 0 holds no piece of the grid");
  const io::BlockData& proto = mine.blocks[0];
  const bool nodes = !proto.x.empty();
  out.attributes = mine.attributes;
  out.text_attributes = mine.text_attributes;
  out.texts = mine.texts;
  for (size_t b = 0; b < dc.global.blocks.size(); ++b) {
    const mesh::Block& gb = dc.global.blocks[b];
    io::BlockData k;
    k.name = gb.name;
    k.ni = gb.ni, k.nj = gb.nj;
    for (const auto& f : proto.cell_fields)
      k.cell_fields.emplace_back(f.first, std::vector<double>(static_cast<size_t>(gb.ni) * gb.nj));
    if (nodes) {
      k.x.resize(static_cast<size_t>(gb.ni + 1) * (gb.nj + 1));
      k.y.resize(k.x.size());
    }
    out.blocks.push_back(std::move(k));
  }
  size_t at = 0;
  for (int r = 0; r < par::size(); ++r) {
    const size_t end = at + static_cast<size_t>(counts[r]);
    for (const mesh::Piece* pc : pieces_of(dc, r)) {
      io::BlockData& k = out.blocks[pc->block];
      const int pni = pc->i1 - pc->i0, pnj = pc->j1 - pc->j0;
      for (auto& f : k.cell_fields)
        for (int j = 0; j < pnj; ++j)
          for (int i = 0; i < pni; ++i)
            f.second[static_cast<size_t>(pc->j0 + j) * k.ni + pc->i0 + i] = all[at++];
      for (std::vector<double>* xy : {&k.x, &k.y}) {
        if (!nodes) break;
        for (int j = 0; j <= pnj; ++j)
          for (int i = 0; i <= pni; ++i)
            (*xy)[static_cast<size_t>(pc->j0 + j) * (k.ni + 1) + pc->i0 + i] = all[at++];
      }
    }
    if (at != end) throw std::logic_error("gather_file_data: piece sizes disagree");
  }
  return out;
}

namespace {

// Where the local blocks of this rank lie in the undivided grid.
struct Place {
  int block, i0, j0, ni, nj;
};
std::vector<Place> local_places(FlowSolver& s, int rank) {
  std::vector<Place> v;
  const Decomposition* dc = s.decomposition();
  if (!dc) {
    const auto& e = s.geometry().ext;
    for (int b = 0; b < e.nb; ++b) v.push_back({b, 0, 0, e.ni_h(b), e.nj_h(b)});
    return v;
  }
  for (const mesh::Piece* pc : pieces_of(*dc, rank))
    v.push_back({pc->block, pc->i0, pc->j0, pc->i1 - pc->i0, pc->j1 - pc->j0});
  return v;
}

// Offsets of the global blocks in the whole-grid layout (nvar values per cell).
std::vector<size_t> block_offsets(FlowSolver& s, int nvar, size_t* total) {
  std::vector<size_t> off;
  size_t at = 0;
  const Decomposition* dc = s.decomposition();
  const int nb = dc ? static_cast<int>(dc->global.blocks.size()) : s.geometry().ext.nb;
  for (int b = 0; b < nb; ++b) {
    off.push_back(at);
    const size_t n = dc ? static_cast<size_t>(dc->global.blocks[b].ni) * dc->global.blocks[b].nj
                        : static_cast<size_t>(s.geometry().ext.ni_h(b)) * s.geometry().ext.nj_h(b);
    at += n * nvar;
  }
  *total = at;
  return off;
}

size_t global_index(const std::vector<size_t>& off, FlowSolver& s, int block, int v, int j, int i) {
  const Decomposition* dc = s.decomposition();
  const int ni = dc ? dc->global.blocks[block].ni : s.geometry().ext.ni_h(block);
  const int nj = dc ? dc->global.blocks[block].nj : s.geometry().ext.nj_h(block);
  return off[block] + (static_cast<size_t>(v) * nj + j) * ni + i;
}

}  // namespace

std::vector<double> gather_field(FlowSolver& s, const Field4& f) {
  const int nvar = static_cast<int>(f.extent(1));
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), f.view());
  const std::vector<Place> mine = local_places(s, par::rank());
  std::vector<double> buf;
  for (size_t b = 0; b < mine.size(); ++b)
    for (int v = 0; v < nvar; ++v)
      for (int j = 0; j < mine[b].nj; ++j)
        for (int i = 0; i < mine[b].ni; ++i) buf.push_back(h(b, v, j + NG, i + NG));
  if (!s.decomposition()) return buf;  // already block after block, variable, j, i
  const std::vector<double> all = par::gather_to_root(buf);
  if (!par::root()) return {};
  size_t total = 0;
  const std::vector<size_t> off = block_offsets(s, nvar, &total);
  std::vector<double> out(total);
  size_t at = 0;
  for (int r = 0; r < par::size(); ++r)
    for (const Place& p : local_places(s, r))
      for (int v = 0; v < nvar; ++v)
        for (int j = 0; j < p.nj; ++j)
          for (int i = 0; i < p.ni; ++i)
            out[global_index(off, s, p.block, v, p.j0 + j, p.i0 + i)] = all[at++];
  return out;
}

void scatter_field(FlowSolver& s, const Field4& f, const std::vector<double>& all,
                   const std::string& what) {
  const int nvar = static_cast<int>(f.extent(1));
  size_t total = 0;
  const std::vector<size_t> off = block_offsets(s, nvar, &total);
  if (all.size() != total)
    throw InputError(what + ": " + std::to_string(all.size()) + " values, this grid needs " +
                     std::to_string(total) + " (another grid or flow model)");
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), f.view());
  const std::vector<Place> mine = local_places(s, par::rank());
  for (size_t b = 0; b < mine.size(); ++b)
    for (int v = 0; v < nvar; ++v)
      for (int j = 0; j < mine[b].nj; ++j)
        for (int i = 0; i < mine[b].ni; ++i)
          h(b, v, j + NG, i + NG) =
              all[global_index(off, s, mine[b].block, v, mine[b].j0 + j, mine[b].i0 + i)];
  Kokkos::deep_copy(f.view(), h);
}

void write_flow_file(FlowSolver& s, const std::string& path, const io::FileData& d, bool xdmf) {
  if (!s.decomposition()) {
    par::root_only([&] { io::write_file(path, d, xdmf); });
    return;
  }
  const io::FileData all = gather_file_data(s, d);
  par::root_only([&] { io::write_file(path, all, xdmf); });
}

io::FileData read_field_file(const std::string& path, bool* verified) {
  std::string bytes;
  int checked = 0;
  par::root_only([&] {
    if (!std::filesystem::exists(path)) throw IoError(path + ": file not found");
    bytes = read_file_bytes(path);
    checked = io::check_image(bytes, path) == io::ImageCheck::Verified ? 1 : 0;
  });
  par::broadcast(bytes);
  checked = par::max(checked);
  if (verified) *verified = checked != 0;
  io::FileData d;
  par::every_rank([&] { d = io::read_image(bytes, path); });
  return d;
}

std::vector<double> gather_wall_values(const Geometry& g, const std::vector<double>& mine, int nv) {
  const std::vector<int>& keys = halo_wall_keys(g);
  const int total = halo_wall_total(g);
  std::vector<double> buf;
  for (size_t k = 0; k < keys.size(); ++k) {
    buf.push_back(static_cast<double>(keys[k]));
    for (int v = 0; v < nv; ++v) buf.push_back(mine[k * nv + v]);
  }
  const std::vector<double> all = par::all_gather(buf);
  std::vector<double> out(static_cast<size_t>(total) * nv, 0.0);
  for (size_t k = 0; k + nv < all.size(); k += nv + 1) {
    const auto key = static_cast<size_t>(all[k]);
    for (int v = 0; v < nv; ++v) out[key * nv + v] = all[k + 1 + v];
  }
  return out;
}

WallFaceData gather_wall_faces(FlowSolver& s, const WallFaceData& mine) {
  return gather_wall_faces(s.geometry(), *s.decomposition(), mine);
}

WallFaceData gather_wall_faces(const Geometry& g, const Decomposition& dc,
                               const WallFaceData& mine) {
  constexpr int NV = 5;  // x, y, sx, sy, p_w
  std::vector<double> buf;
  for (size_t k = 0; k < mine.x.size(); ++k)
    for (double v : {mine.x[k], mine.y[k], mine.sx[k], mine.sy[k], mine.pw[k]}) buf.push_back(v);
  const std::vector<double> all = gather_wall_values(g, buf, NV);
  const size_t total = all.size() / NV;
  WallFaceData out;
  out.x.resize(total), out.y.resize(total), out.sx.resize(total), out.sy.resize(total);
  out.pw.resize(total);
  for (size_t k = 0; k < total; ++k) {
    out.x[k] = all[NV * k], out.y[k] = all[NV * k + 1], out.sx[k] = all[NV * k + 2];
    out.sy[k] = all[NV * k + 3], out.pw[k] = all[NV * k + 4];
  }
  // Block, segment and cell of each face, as the serial wall face list runs.
  for (size_t b = 0; b < dc.global.blocks.size(); ++b) {
    const auto& segs = dc.global.blocks[b].segments;
    for (size_t so = 0; so < segs.size(); ++so) {
      if (segs[so].type != mesh::BcType::Wall) continue;
      for (int t = segs[so].begin; t < segs[so].end; ++t) {
        out.block.push_back(static_cast<int>(b));
        out.seg.push_back(static_cast<int>(so));
        out.side.push_back(static_cast<int>(segs[so].side));
        out.t.push_back(t);
      }
    }
  }
  return out;
}

void load_state_decomposed(FlowSolver& s, const io::FileData& d, const std::string& file) {
  const Decomposition& dc = *s.decomposition();
  if (d.blocks.size() != dc.global.blocks.size())
    throw InputError(file + ": " + std::to_string(d.blocks.size()) + " blocks, the grid has " +
                     std::to_string(dc.global.blocks.size()));
  auto w = Kokkos::create_mirror_view_and_copy(HostSpace(), s.fields().w.view());
  const char* names[4] = {"rho", "rhou", "rhov", "rhoE"};
  for (const auto& pc : dc.part.pieces) {
    if (pc.rank != dc.rank) continue;
    const io::BlockData& k = d.blocks[pc.block];
    const mesh::Block& gb = dc.global.blocks[pc.block];
    if (k.ni != gb.ni || k.nj != gb.nj)
      throw InputError(file + ": block " + std::to_string(pc.block) + " has " +
                       std::to_string(k.ni) + " x " + std::to_string(k.nj) + " cells, the grid " +
                       std::to_string(gb.ni) + " x " + std::to_string(gb.nj));
    for (int v = 0; v < NVAR; ++v) {
      const std::vector<double>* f = nullptr;
      for (auto& [n, vals] : k.cell_fields)
        if (n == names[v]) f = &vals;
      if (!f)
        throw InputError(file + ": block " + std::to_string(pc.block) + " has no field '" +
                         names[v] + "'");
      for (int j = pc.j0; j < pc.j1; ++j)
        for (int i = pc.i0; i < pc.i1; ++i)
          w(pc.local, v, j - pc.j0 + NG, i - pc.i0 + NG) = (*f)[static_cast<size_t>(j) * k.ni + i];
    }
  }
  Kokkos::deep_copy(s.fields().w.view(), w);
}

}  // namespace osprey::driver
