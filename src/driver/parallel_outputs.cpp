#include "driver/parallel_outputs.hpp"

#include "core/error.hpp"
#include "driver/environment.hpp"
#include "io/parallel_file.hpp"
#include "kernels/halo.hpp"
#include "kernels/parallel.hpp"

namespace osprey::driver {

void write_flow_file(FlowSolver& s, const std::string& path, const io::FileData& d, bool xdmf) {
  const Decomposition* dc = s.decomposition();
  if (!dc) {
    if (Environment::root()) io::write_file(path, d, xdmf);
    return;
  }
#ifdef OSPREY_HAVE_MPI
  std::vector<io::PiecePlace> place;
  for (const auto& pc : dc->part.pieces)
    if (pc.rank == dc->rank) place.push_back({pc.block, pc.i0, pc.j0});  // Piece::local order
  std::vector<io::GlobalBlock> blocks;
  for (const auto& b : dc->global.blocks) blocks.push_back({b.name, b.ni, b.nj});
  io::write_file_parallel(par::comm(), path, d, place, blocks, xdmf);
#endif
}

WallFaceData gather_wall_faces(FlowSolver& s, const WallFaceData& mine) {
  const Decomposition& dc = *s.decomposition();
  const std::vector<int>& keys = halo_wall_keys(s.geometry());
  const int total = halo_wall_total(s.geometry());
  constexpr int NV = 6;  // key, x, y, sx, sy, p_w
  std::vector<double> buf;
  for (size_t k = 0; k < keys.size(); ++k)
    for (double v :
         {static_cast<double>(keys[k]), mine.x[k], mine.y[k], mine.sx[k], mine.sy[k], mine.pw[k]})
      buf.push_back(v);
  std::vector<double> all = buf;
#ifdef OSPREY_HAVE_MPI
  const int nr = par::size();
  std::vector<int> counts(nr), displs(nr, 0);
  int mc = static_cast<int>(buf.size());
  MPI_Allgather(&mc, 1, MPI_INT, counts.data(), 1, MPI_INT, par::comm());
  for (int r = 1; r < nr; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  all.resize(static_cast<size_t>(displs[nr - 1] + counts[nr - 1]));
  MPI_Allgatherv(buf.data(), mc, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 par::comm());
#endif
  WallFaceData out;
  out.x.resize(total), out.y.resize(total), out.sx.resize(total), out.sy.resize(total);
  out.pw.resize(total);
  for (size_t k = 0; k + NV - 1 < all.size(); k += NV) {
    const auto key = static_cast<size_t>(all[k]);
    out.x[key] = all[k + 1], out.y[key] = all[k + 2], out.sx[key] = all[k + 3];
    out.sy[key] = all[k + 4], out.pw[key] = all[k + 5];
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
