// gamma_tr from one value per wall face onto the cells of a rank's pieces
// (driver/viscous_model.hpp set_face_intermittency, issue 22): the wall faces
// come in the undivided grid's order (gather_wall_faces), the cells are the
// pieces of a decomposition. Every cell of every rank's pieces must get the
// value of the wall face at the bottom of its column in the undivided grid,
// and the wake columns 1, so a run on several ranks gets the one-rank field.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "driver/case_options.hpp"
#include "driver/viscous_model.hpp"
#include "kernels/halo.hpp"
#include "mesh/grid_options.hpp"
#include "support/case_runner.hpp"
#include "support/device_access.hpp"

using namespace osprey;

TEST(IntermittencyMap, PiecesOfADecompositionGetTheirColumnsFaceValues) {
  Schema schema;
  driver::declare_case_options(schema);
  const Config cfg = Config::load(
      schema, osprey::testing::input_path("naca0012_free_m016.toml"),
      {"grid.cells_airfoil=64", "grid.cells_wake=16", "grid.cells_normal=16", "grid.levels=1"});
  const mesh::Grid grid = mesh::build_grid(cfg);
  // The wall faces of the undivided grid as gather_wall_faces orders them.
  WallFaceData wd;
  std::vector<double> face_gamma;
  for (std::size_t b = 0; b < grid.blocks.size(); ++b)
    for (std::size_t so = 0; so < grid.blocks[b].segments.size(); ++so) {
      const mesh::BoundarySegment& sg = grid.blocks[b].segments[so];
      if (sg.type != mesh::BcType::Wall) continue;
      for (int t = sg.begin; t < sg.end; ++t) {
        wd.block.push_back(static_cast<int>(b));
        wd.seg.push_back(static_cast<int>(so));
        wd.side.push_back(static_cast<int>(sg.side));
        wd.t.push_back(t);
        wd.x.push_back(0.0);
        face_gamma.push_back(0.001 * (t + 1));
      }
    }
  ASSERT_EQ(wd.x.size(), 64u);
  const int wall_begin = wd.t.front(), wall_end = wd.t.back() + 1;
  auto expected = [&](int i) { return i >= wall_begin && i < wall_end ? 0.001 * (i + 1) : 1.0; };
  bool offset = false;    // some piece starts inside the wall: the mapping is exercised
  bool off_wall = false;  // some piece does not touch the wall (a cut along j)
  // 1 rank (no decomposition), 3 ranks cut along i, 4 ranks cut along i and j
  // (OSPREY_PIECES_J, mesh/partition.cpp).
  for (const auto& [ranks, pieces_j] : {std::pair<int, int>{1, 0}, {3, 0}, {4, 2}}) {
    if (pieces_j)
      ::setenv("OSPREY_PIECES_J", std::to_string(pieces_j).c_str(), 1);
    else
      ::unsetenv("OSPREY_PIECES_J");
    for (int rank = 0; rank < ranks; ++rank) {
      const Decomposition dc(grid, ranks, rank, 1);
      const Geometry g = build_geometry(dc.local);
      driver::ViscousLevel L;
      L.t = make_turbulence_fields(g);
      std::vector<std::pair<int, int>> pieces;
      for (int b = 0; b < g.ext.nb; ++b)
        for (const auto& pc : dc.part.pieces)
          if (pc.rank == rank && pc.local == b) pieces.emplace_back(pc.block, pc.i0);
      ASSERT_EQ(static_cast<int>(pieces.size()), g.ext.nb);
      for (const auto& p : pieces) offset |= p.second > wall_begin;
      for (const auto& pc : dc.part.pieces) off_wall |= pc.rank == rank && pc.j0 > 0;
      driver::set_face_intermittency(g, wd, L, ranks == 1 ? nullptr : &dc, face_gamma, "test");
      osprey::testing::HostField4 h(L.t.gamma);
      long cells = 0;
      for (int b = 0; b < g.ext.nb; ++b)
        for (int j = 0; j < g.ext.nj_h(b); ++j)
          for (int i = 0; i < g.ext.ni_h(b); ++i, ++cells)
            ASSERT_EQ(h(b, 0, j, i), expected(pieces[b].second + i))
                << ranks << " ranks, rank " << rank << ", piece " << b << " cell " << i << "," << j;
      EXPECT_GT(cells, 0);
    }
  }
  ::unsetenv("OSPREY_PIECES_J");
  EXPECT_TRUE(offset);
  EXPECT_TRUE(off_wall);
}
