// Domain decomposition (mesh/partition.hpp): the pieces tile every block once,
// cuts sit at multiples of the multigrid factor, cells per rank stay within 5%
// where the grid allows, and every rank's local grid passes the topology checks.
#include <gtest/gtest.h>

#include <numeric>

#include "core/error.hpp"
#include "mesh/partition.hpp"
#include "support/test_grids.hpp"

using namespace osprey;

namespace {

mesh::Grid box(int ni, int nj, bool periodic = false) {
  osprey::testing::BoxSpec s;
  s.ni = ni, s.nj = nj, s.periodic_i = periodic;
  return osprey::testing::make_box(s);
}

void expect_valid(const mesh::Grid& g, const mesh::Partition& p, int multiple) {
  // Each cell of each block in exactly one piece; cuts at multiples.
  for (size_t b = 0; b < g.blocks.size(); ++b) {
    std::vector<int> hits(static_cast<size_t>(g.blocks[b].ni) * g.blocks[b].nj, 0);
    for (auto& pc : p.pieces) {
      if (pc.block != static_cast<int>(b)) continue;
      EXPECT_EQ(pc.i0 % multiple, 0);
      EXPECT_EQ(pc.j0 % multiple, 0);
      EXPECT_GE(pc.i1 - pc.i0, 2 * multiple);
      EXPECT_GE(pc.j1 - pc.j0, 2 * multiple);
      for (int j = pc.j0; j < pc.j1; ++j)
        for (int i = pc.i0; i < pc.i1; ++i) ++hits[static_cast<size_t>(j) * g.blocks[b].ni + i];
    }
    for (int h : hits) ASSERT_EQ(h, 1);
  }
  long total = 0;
  for (int r = 0; r < p.ranks; ++r) {
    const mesh::Grid l = mesh::local_grid(g, p, r);
    ASSERT_FALSE(l.blocks.empty()) << "rank " << r;
    EXPECT_NO_THROW(mesh::validate_topology(l)) << "rank " << r;
    total += l.cells();
  }
  EXPECT_EQ(total, g.cells());
}

}  // namespace

TEST(Partition, CGridSizedBlockBalancedOn1To8Ranks) {
  // The transonic case's C-grid: 256 x 64 cells, 4 multigrid levels (cuts at 8).
  const mesh::Grid g = box(256, 64);
  for (int r = 1; r <= 8; ++r) {
    const mesh::Partition p = mesh::partition_grid(g, r, 8);
    expect_valid(g, p, 8);
    // 5% where the multigrid granularity allows (32 strips of 8 columns: 1-4
    // and 8 ranks); else at most one strip above the mean (5, 6, 7 ranks).
    const double strip = 8.0 * 64 / (256.0 * 64 / r);
    EXPECT_LE(p.imbalance(), (r <= 4 || r == 8) ? 0.05 : strip) << r << " ranks: " << p.describe();
  }
  // Two ranks: two 128 x 64 pieces (the shorter cut).
  const mesh::Partition p2 = mesh::partition_grid(g, 2, 8);
  EXPECT_EQ(p2.px[0], 2);
  EXPECT_EQ(p2.py[0], 1);
}

TEST(Partition, SeveralBlocksPerRankAndRankShares) {
  mesh::Grid g = box(64, 32);
  g.blocks.push_back(box(32, 32).blocks[0]);
  g.blocks.push_back(box(32, 16).blocks[0]);
  // Fewer ranks than blocks: whole blocks, largest first to the least loaded.
  const mesh::Partition p2 = mesh::partition_grid(g, 2, 4);
  expect_valid(g, p2, 4);
  EXPECT_EQ(p2.pieces.size(), 3u);
  EXPECT_LE(p2.imbalance(), 0.2);  // 2048 vs 1024 + 512 cells: as close as whole blocks get
  // More ranks than blocks: shares proportional to the cells (4 : 2 : 1 of 7).
  const mesh::Partition p7 = mesh::partition_grid(g, 7, 4);
  expect_valid(g, p7, 4);
  EXPECT_EQ(p7.px[0] * p7.py[0], 4);
  EXPECT_EQ(p7.px[1] * p7.py[1], 2);
  EXPECT_EQ(p7.px[2] * p7.py[2], 1);
  EXPECT_LE(p7.imbalance(), 0.05) << p7.describe();
}

TEST(Partition, ConnectionsBecomeHaloSegments) {
  const mesh::Grid g = box(32, 16, true);  // periodic in i: IMin <-> IMax connection
  const mesh::Partition p = mesh::partition_grid(g, 2, 2);
  expect_valid(g, p, 2);
  for (int r = 0; r < 2; ++r)
    for (auto& b : mesh::local_grid(g, p, r).blocks)
      for (auto& s : b.segments) EXPECT_NE(s.type, mesh::BcType::Connection);
}

TEST(Partition, TooManyRanksIsAnInputError) {
  const mesh::Grid g = box(32, 16);
  EXPECT_THROW(mesh::partition_grid(g, 16, 8), InputError);
}
