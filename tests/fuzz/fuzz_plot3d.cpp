// Fuzz target: the Plot3D grid reader (mesh/plot3d.hpp), formatted and
// unformatted, whole and multi-block, as `grid.source = "plot3d"` reads it
// with grid.plot3d_format auto, formatted and unformatted.
// Checks on an accepted file: every block has (ni+1)(nj+1) finite nodes and
// ni, nj >= 1, and writing the grid in the layout found and reading it back
// gives the same nodes bit for bit (the reader and writer agree).
#include <cmath>
#include <cstring>

#include "fuzz_target.hpp"
#include "mesh/plot3d.hpp"

using namespace osprey;

namespace {

bool same_nodes(const mesh::Grid& a, const mesh::Grid& b) {
  if (a.blocks.size() != b.blocks.size()) return false;
  for (size_t k = 0; k < a.blocks.size(); ++k) {
    const mesh::Block &p = a.blocks[k], &q = b.blocks[k];
    if (p.ni != q.ni || p.nj != q.nj || p.x.size() != q.x.size()) return false;
    // Bit patterns: -0.0 and 0.0 differ, NaN never compares equal.
    if (std::memcmp(p.x.data(), q.x.data(), p.x.size() * sizeof(double)) != 0 ||
        std::memcmp(p.y.data(), q.y.data(), p.y.size() * sizeof(double)) != 0)
      return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static fuzz::InputFile file;
  const std::string& path = file.write(data, size);
  for (auto format :
       {mesh::Plot3dFormat::Auto, mesh::Plot3dFormat::Formatted, mesh::Plot3dFormat::Unformatted}) {
    fuzz::expect_reader_errors([&] {
      mesh::Plot3dLayout lay;
      const mesh::Grid g = mesh::read_plot3d(path, format, &lay);
      FUZZ_CHECK(!g.blocks.empty(), "no blocks");
      for (const mesh::Block& b : g.blocks) {
        FUZZ_CHECK(b.ni >= 1 && b.nj >= 1, b.name + ": fewer than one cell");
        const size_t n = static_cast<size_t>(b.ni + 1) * (b.nj + 1);
        FUZZ_CHECK(b.x.size() == n && b.y.size() == n, b.name + ": node count");
        for (size_t k = 0; k < n; ++k)
          FUZZ_CHECK(std::isfinite(b.x[k]) && std::isfinite(b.y[k]), b.name + ": non-finite node");
      }
      // Round trip in the layout found; a single-precision file holds floats,
      // which a single-precision rewrite keeps exactly.
      static fuzz::InputFile back("back");
      const std::string bytes = mesh::plot3d_bytes(g, lay);
      const mesh::Grid h = fuzz::must_accept("the grid written reads back", [&] {
        return mesh::read_plot3d(
            back.write(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()),
            lay.formatted ? mesh::Plot3dFormat::Formatted : mesh::Plot3dFormat::Unformatted);
      });
      FUZZ_CHECK(same_nodes(g, h), "the grid written in the layout read reads back different");
    });
  }
  return 0;
}
