#include "io/parallel_file.hpp"

#ifdef OSPREY_HAVE_MPI
#include <hdf5.h>

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace osprey::io {
namespace {

struct H5 {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  H5(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5() {
    if (id >= 0 && close) close(id);
  }
  H5(const H5&) = delete;
  H5& operator=(const H5&) = delete;
  operator hid_t() const { return id; }
};

void check(bool ok, const std::string& file, const std::string& what) {
  if (!ok) throw IoError(file + ": parallel HDF5 error while " + what);
}

// Attributes are metadata: every rank writes the same value (collective).
void attr(hid_t obj, const std::string& file, const std::string& name, double v) {
  H5 sp(H5Screate(H5S_SCALAR), H5Sclose);
  H5 a(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, &v) >= 0, file, "writing attribute " + name);
}
void text_attr(hid_t obj, const std::string& file, const std::string& name, const std::string& v) {
  H5 sp(H5Screate(H5S_SCALAR), H5Sclose);
  H5 t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, v.size() + 1);
  H5 a(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(a >= 0 && H5Awrite(a, t, v.c_str()) >= 0, file, "writing attribute " + name);
}

// A piece's part of a dataset: file rows [r0, r0 + nr) x cols [c0, c0 + nc)
// from a memory array of mrows x mcols (the piece, i fastest).
struct Slab {
  hsize_t r0, c0, nr, nc, mrows, mcols;
  const double* data;
};

void write_slabs(hid_t ds, hid_t dxpl, const std::string& file, const std::string& name,
                 const std::vector<Slab>& mine, int calls) {
  H5 fs(H5Dget_space(ds), H5Sclose);
  // Collective transfers: every rank makes `calls` writes, empty where it has
  // no (more) pieces of this block.
  for (int k = 0; k < calls; ++k) {
    H5Sselect_none(fs);
    if (k < static_cast<int>(mine.size())) {
      const Slab& s = mine[k];
      hsize_t start[2] = {s.r0, s.c0}, count[2] = {s.nr, s.nc};
      H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
      hsize_t mdims[2] = {s.mrows, s.mcols};
      H5 ms(H5Screate_simple(2, mdims, nullptr), H5Sclose);
      hsize_t m0[2] = {0, 0};
      H5Sselect_hyperslab(ms, H5S_SELECT_SET, m0, nullptr, count, nullptr);
      check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, dxpl, s.data) >= 0, file, "writing " + name);
    } else {
      hsize_t one[1] = {1};
      H5 ms(H5Screate_simple(1, one, nullptr), H5Sclose);
      H5Sselect_none(ms);
      double dummy = 0;
      check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, dxpl, &dummy) >= 0, file, "writing " + name);
    }
  }
}

}  // namespace

void write_file_parallel(MPI_Comm comm, const std::string& h5path, const FileData& local,
                         const std::vector<PiecePlace>& place,
                         const std::vector<GlobalBlock>& blocks, bool xdmf) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // Rank 0's temporary name (it carries the process id) for everyone.
  std::string tmp = temp_name_for(h5path);
  int len = static_cast<int>(tmp.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, comm);
  tmp.resize(len);
  MPI_Bcast(tmp.data(), len, MPI_CHAR, 0, comm);
  const int nb = static_cast<int>(blocks.size());
  // Writes per block: the most pieces of that block on one rank.
  std::vector<int> mine(nb, 0), calls(nb, 0);
  for (auto& p : place) ++mine[p.block];
  MPI_Allreduce(mine.data(), calls.data(), nb, MPI_INT, MPI_MAX, comm);
  // The field names of the pieces (the same on every rank with pieces).
  std::vector<std::string> fields;
  bool nodes = false;
  if (!local.blocks.empty()) {
    for (auto& [n, v] : local.blocks[0].cell_fields) fields.push_back(n);
    nodes = !local.blocks[0].x.empty();
  }
  {
    H5 fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
    H5 f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
    check(f >= 0, h5path, "creating " + tmp);
    H5 dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
    H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
    for (auto& [k, v] : local.attributes) attr(f, h5path, k, v);
    for (auto& [k, v] : local.text_attributes) text_attr(f, h5path, k, v);
    attr(f, h5path, "blocks", static_cast<double>(nb));
    for (int b = 0; b < nb; ++b) {
      const std::string gname = "block" + std::to_string(b);
      H5 g(H5Gcreate2(f, gname.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
      check(g >= 0, h5path, "creating group " + gname);
      attr(g, h5path, "ni", blocks[b].ni);
      attr(g, h5path, "nj", blocks[b].nj);
      text_attr(g, h5path, "name", blocks[b].name);
      auto dataset = [&](const std::string& name, int rows, int cols, bool node_field, int fi) {
        hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
        H5 sp(H5Screate_simple(2, dims, nullptr), H5Sclose);
        H5 ds(H5Dcreate2(g, name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Dclose);
        check(ds >= 0, h5path, "creating dataset " + gname + "/" + name);
        std::vector<Slab> slabs;
        for (size_t k = 0; k < place.size(); ++k) {
          if (place[k].block != b) continue;
          const BlockData& pc = local.blocks[k];
          Slab s;
          s.r0 = place[k].j0, s.c0 = place[k].i0;
          if (node_field) {
            // Node rows/columns shared with the next piece are written by that piece.
            s.mrows = pc.nj + 1, s.mcols = pc.ni + 1;
            s.nr = pc.nj + (place[k].j0 + pc.nj == blocks[b].nj ? 1 : 0);
            s.nc = pc.ni + (place[k].i0 + pc.ni == blocks[b].ni ? 1 : 0);
            s.data = name == "x" ? pc.x.data() : pc.y.data();
          } else {
            s.mrows = s.nr = pc.nj, s.mcols = s.nc = pc.ni;
            s.data = pc.cell_fields[fi].second.data();
          }
          slabs.push_back(s);
        }
        write_slabs(ds, dxpl, h5path, gname + "/" + name, slabs, calls[b]);
      };
      if (nodes) {
        dataset("x", blocks[b].nj + 1, blocks[b].ni + 1, true, -1);
        dataset("y", blocks[b].nj + 1, blocks[b].ni + 1, true, -1);
      }
      for (size_t fi = 0; fi < fields.size(); ++fi)
        dataset(fields[fi], blocks[b].nj, blocks[b].ni, false, static_cast<int>(fi));
    }
    check(H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0, h5path, "flushing");
  }
  MPI_Barrier(comm);
  if (rank == 0) {
    commit_temp_file(tmp, h5path);
    if (xdmf) {
      FileData sk;
      for (auto& gb : blocks) {
        BlockData k;
        k.name = gb.name, k.ni = gb.ni, k.nj = gb.nj;
        for (auto& n : fields) k.cell_fields.emplace_back(n, std::vector<double>{});
        sk.blocks.push_back(std::move(k));
      }
      std::filesystem::path p(h5path);
      write_file_atomic(p.replace_extension(".xdmf").string(),
                        xdmf_text(std::filesystem::path(h5path).filename().string(), sk));
    }
  }
  MPI_Barrier(comm);
}

}  // namespace osprey::io
#endif
