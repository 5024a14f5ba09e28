#include "io/flow_file.hpp"

#include <hdf5.h>

#include <filesystem>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace osprey::io {
namespace {

// Closes an HDF5 handle when it goes out of scope.
struct H5Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  H5Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5Handle() {
    if (id >= 0 && close) close(id);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  operator hid_t() const { return id; }
};

void check(bool ok, const std::string& file, const std::string& what) {
  if (!ok) throw IoError(file + ": HDF5 error while " + what);
}

void write_dataset(hid_t grp, const std::string& file, const std::string& name, int nj, int ni,
                   const std::vector<double>& v) {
  check(v.size() == static_cast<size_t>(ni) * nj, file, "sizing dataset " + name);
  hsize_t dims[2] = {static_cast<hsize_t>(nj), static_cast<hsize_t>(ni)};
  H5Handle sp(H5Screate_simple(2, dims, nullptr), H5Sclose);
  H5Handle ds(
      H5Dcreate2(grp, name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  check(ds >= 0, file, "creating dataset " + name);
  check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0, file,
        "writing dataset " + name);
}

void write_attr(hid_t obj, const std::string& file, const std::string& name, double v) {
  H5Handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle a(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
  check(a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, &v) >= 0, file, "writing attribute " + name);
}

void write_text_attr(hid_t obj, const std::string& file, const std::string& name,
                     const std::string& v) {
  H5Handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, v.size() + 1);
  H5Handle a(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(a >= 0 && H5Awrite(a, t, v.c_str()) >= 0, file, "writing attribute " + name);
}

}  // namespace

std::string xdmf_text(const std::string& h5name, const FileData& d) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"flow\" GridType=\"Collection\" "
       "CollectionType=\"Spatial\">\n";
  for (size_t b = 0; b < d.blocks.size(); ++b) {
    const BlockData& k = d.blocks[b];
    const std::string g = "block" + std::to_string(b);
    auto item = [&](const std::string& ds, int nj, int ni) {
      std::ostringstream s;
      s << "<DataItem Dimensions=\"" << nj << " " << ni
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5name << ":/" << g << "/"
        << ds << "</DataItem>";
      return s.str();
    };
    x << "   <Grid Name=\"" << (k.name.empty() ? g : k.name) << "\" GridType=\"Uniform\">\n"
      << "    <Topology TopologyType=\"2DSMesh\" NumberOfElements=\"" << k.nj + 1 << " " << k.ni + 1
      << "\"/>\n"
      << "    <Geometry GeometryType=\"X_Y\">\n     " << item("x", k.nj + 1, k.ni + 1) << "\n     "
      << item("y", k.nj + 1, k.ni + 1) << "\n    </Geometry>\n";
    bool vx = false, vy = false;
    for (auto& [name, v] : k.cell_fields) {
      vx |= name == "velocity_x";
      vy |= name == "velocity_y";
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n     "
        << item(name, k.nj, k.ni) << "\n    </Attribute>\n";
    }
    if (vx && vy) {
      // ParaView shows a 2-D vector from two components joined with a zero z.
      x << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n"
        << "     <DataItem ItemType=\"Function\" Function=\"JOIN($0, $1, 0*$0)\" Dimensions=\""
        << k.nj << " " << k.ni << " 3\">\n      " << item("velocity_x", k.nj, k.ni) << "\n      "
        << item("velocity_y", k.nj, k.ni) << "\n     </DataItem>\n    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x.str();
}

void write_file(const std::string& h5path, const FileData& d, bool xdmf) {
  const std::string tmp = temp_name_for(h5path);
  {
    H5Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    check(f >= 0, h5path, "creating " + tmp);
    for (auto& [k, v] : d.attributes) write_attr(f, h5path, k, v);
    for (auto& [k, v] : d.text_attributes) write_text_attr(f, h5path, k, v);
    write_attr(f, h5path, "blocks", static_cast<double>(d.blocks.size()));
    for (size_t b = 0; b < d.blocks.size(); ++b) {
      const BlockData& k = d.blocks[b];
      const std::string gname = "block" + std::to_string(b);
      H5Handle g(H5Gcreate2(f, gname.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
      check(g >= 0, h5path, "creating group " + gname);
      write_attr(g, h5path, "ni", k.ni);
      write_attr(g, h5path, "nj", k.nj);
      write_text_attr(g, h5path, "name", k.name);
      if (!k.x.empty()) {
        write_dataset(g, h5path, "x", k.nj + 1, k.ni + 1, k.x);
        write_dataset(g, h5path, "y", k.nj + 1, k.ni + 1, k.y);
      }
      for (auto& [name, v] : k.cell_fields) write_dataset(g, h5path, name, k.nj, k.ni, v);
    }
    check(H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0, h5path, "flushing");
  }
  commit_temp_file(tmp, h5path);
  if (xdmf) {
    std::filesystem::path p(h5path);
    write_file_atomic(p.replace_extension(".xdmf").string(),
                      xdmf_text(std::filesystem::path(h5path).filename().string(), d));
  }
}

FileData read_file(const std::string& h5path) {
  FileData d;
  if (!std::filesystem::exists(h5path)) throw IoError(h5path + ": file not found");
  H5Handle f(H5Fopen(h5path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  check(f >= 0, h5path, "opening");
  // File attributes (numbers only; text attributes are informational). They sit
  // on the root group: H5Aget_num_attrs does not take a file id.
  H5Handle root(H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose);
  check(root >= 0, h5path, "opening the root group");
  const int nattr = H5Aget_num_attrs(root);
  for (int a = 0; a < nattr; ++a) {
    H5Handle at(H5Aopen_by_idx(root, ".", H5_INDEX_NAME, H5_ITER_INC, a, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
    char name[256];
    H5Aget_name(at, sizeof name, name);
    H5Handle t(H5Aget_type(at), H5Tclose);
    if (H5Tget_class(t) == H5T_FLOAT) {
      double v = 0;
      H5Aread(at, H5T_NATIVE_DOUBLE, &v);
      d.attributes[name] = v;
    }
  }
  if (!d.attributes.count("blocks")) throw IoError(h5path + ": no 'blocks' attribute");
  const int nb = static_cast<int>(d.attributes["blocks"]);
  for (int b = 0; b < nb; ++b) {
    const std::string gname = "block" + std::to_string(b);
    H5Handle g(H5Gopen2(f, gname.c_str(), H5P_DEFAULT), H5Gclose);
    check(g >= 0, h5path, "opening group " + gname);
    BlockData k;
    double ni = 0, nj = 0;
    {
      H5Handle a(H5Aopen(g, "ni", H5P_DEFAULT), H5Aclose);
      check(a >= 0, h5path, gname + " has no 'ni'");
      H5Aread(a, H5T_NATIVE_DOUBLE, &ni);
      H5Handle c(H5Aopen(g, "nj", H5P_DEFAULT), H5Aclose);
      check(c >= 0, h5path, gname + " has no 'nj'");
      H5Aread(c, H5T_NATIVE_DOUBLE, &nj);
    }
    k.ni = static_cast<int>(ni);
    k.nj = static_cast<int>(nj);
    hsize_t n = 0;
    H5Gget_num_objs(g, &n);
    for (hsize_t o = 0; o < n; ++o) {
      char name[256];
      H5Gget_objname_by_idx(g, o, name, sizeof name);
      H5Handle ds(H5Dopen2(g, name, H5P_DEFAULT), H5Dclose);
      H5Handle sp(H5Dget_space(ds), H5Sclose);
      const hssize_t cnt = H5Sget_simple_extent_npoints(sp);
      std::vector<double> v(static_cast<size_t>(cnt));
      check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0, h5path,
            "reading " + gname + "/" + name);
      const std::string nm = name;
      if (nm == "x")
        k.x = std::move(v);
      else if (nm == "y")
        k.y = std::move(v);
      else
        k.cell_fields.emplace_back(nm, std::move(v));
    }
    d.blocks.push_back(std::move(k));
  }
  return d;
}

}  // namespace osprey::io
