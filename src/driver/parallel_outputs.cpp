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
