#include "io/flow_file.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/checksum.hpp"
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

// HDF5 prints its whole error stack on stderr by default (hundreds of lines for
// one failure); Osprey reports the failure itself, with HDF5's innermost reason.
void quiet_hdf5() {
  static const bool once = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

herr_t innermost(unsigned n, const H5E_error2_t* e, void* out) {
  if (n == 0 && e && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}

void check(bool ok, const std::string& file, const std::string& what) {
  if (ok) return;
  std::string why;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &why);
  H5Eclear2(H5E_DEFAULT);
  throw IoError(file + ": HDF5 error while " + what + (why.empty() ? "" : " (" + why + ")"));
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

// --- files as byte images ---------------------------------------------------
// HDF5 builds the file in memory (core driver, no backing store); Osprey
// writes the bytes itself through write_file_atomic. A full disk or any other
// write error is then one IoError with the system's reason and no HDF5 state
// left open (an HDF5 file whose flush failed stays open inside the library and
// crashed at MPI_Finalize), and the image gets its checksum before it is
// written: the first kUserBlock bytes are an HDF5 user block (ignored by HDF5
// and every HDF5 reader) holding "OSPREY-HDF5 1", the file size and the CRC-32
// of the whole file (put_user_block).

namespace {

constexpr size_t kUserBlock = 512;
const char kMagic[] = "OSPREY-HDF5 1\n";
const unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

void write_contents(hid_t f, const std::string& h5path, const FileData& d) {
  for (auto& [k, v] : d.attributes) write_attr(f, h5path, k, v);
  for (auto& [k, v] : d.text_attributes) write_text_attr(f, h5path, k, v);
  write_attr(f, h5path, "blocks", static_cast<double>(d.blocks.size()));
  if (!d.texts.empty()) {
    H5Handle g(H5Gcreate2(f, "texts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    check(g >= 0, h5path, "creating group texts");
    for (auto& [name, text] : d.texts) {
      hsize_t n[1] = {static_cast<hsize_t>(text.size())};
      H5Handle sp(n[0] > 0 ? H5Screate_simple(1, n, nullptr) : H5Screate(H5S_NULL), H5Sclose);
      H5Handle ds(
          H5Dcreate2(g, name.c_str(), H5T_NATIVE_UCHAR, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
          H5Dclose);
      check(ds >= 0, h5path, "creating texts/" + name);
      if (n[0] > 0)
        check(H5Dwrite(ds, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) >= 0,
              h5path, "writing texts/" + name);
    }
  }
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
}

// The user block of `image` (whose first kUserBlock bytes are replaced): the
// CRC-32 covers the whole file, this block too, with its own 8 digits taken
// as "00000000", so that no byte of the file escapes the check.
void put_user_block(std::string& image) {
  std::string ub =
      std::string(kMagic) + "bytes " + std::to_string(image.size()) + "\ncrc32 00000000\n";
  const size_t digits = ub.size() - 9;
  ub.resize(kUserBlock, '\0');
  std::memcpy(image.data(), ub.data(), kUserBlock);
  const std::string crc = hex32(crc32(image));
  std::memcpy(image.data() + digits, crc.data(), 8);
}

// Value of "key <value>\n" in the user block text, empty when absent.
std::string block_value(const std::string& ub, const std::string& key) {
  const size_t p = ub.find("\n" + key + " ");
  if (p == std::string::npos) return "";
  const size_t b = p + key.size() + 2, e = ub.find('\n', b);
  return e == std::string::npos ? "" : ub.substr(b, e - b);
}

// Blocks, sizes and datasets of an open file; every count and size is checked
// before it is used, so a damaged file without a checksum is refused too.
FileData read_contents(hid_t f, const std::string& h5path) {
  FileData d;
  // File attributes (numbers only; text attributes are informational). They sit
  // on the root group: H5Aget_num_attrs does not take a file id.
  H5Handle root(H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose);
  check(root >= 0, h5path, "opening the root group");
  const int nattr = H5Aget_num_attrs(root);
  check(nattr >= 0, h5path, "counting the file attributes");
  for (int a = 0; a < nattr; ++a) {
    H5Handle at(H5Aopen_by_idx(root, ".", H5_INDEX_NAME, H5_ITER_INC, a, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
    check(at >= 0, h5path, "opening attribute " + std::to_string(a));
    char name[256] = {0};
    check(H5Aget_name(at, sizeof name, name) >= 0, h5path, "reading an attribute name");
    H5Handle t(H5Aget_type(at), H5Tclose);
    H5Handle sp(H5Aget_space(at), H5Sclose);
    if (t >= 0 && H5Tget_class(t) == H5T_FLOAT && sp >= 0 &&
        H5Sget_simple_extent_npoints(sp) == 1) {
      double v = 0;
      check(H5Aread(at, H5T_NATIVE_DOUBLE, &v) >= 0, h5path,
            std::string("reading attribute ") + name);
      d.attributes[name] = v;
    }
  }
  if (!d.attributes.count("blocks")) throw IoError(h5path + ": no 'blocks' attribute");
  if (H5Lexists(f, "texts", H5P_DEFAULT) > 0) {
    H5Handle g(H5Gopen2(f, "texts", H5P_DEFAULT), H5Gclose);
    check(g >= 0, h5path, "opening group texts");
    hsize_t n = 0;
    check(H5Gget_num_objs(g, &n) >= 0, h5path, "listing texts");
    for (hsize_t o = 0; o < n; ++o) {
      char name[256] = {0};
      check(H5Gget_objname_by_idx(g, o, name, sizeof name) >= 0, h5path, "listing texts");
      H5Handle ds(H5Dopen2(g, name, H5P_DEFAULT), H5Dclose);
      check(ds >= 0, h5path, std::string("opening texts/") + name);
      H5Handle sp(H5Dget_space(ds), H5Sclose);
      const hssize_t cnt = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
      if (cnt < 0 || cnt > (hssize_t{1} << 32))
        throw IoError(h5path + ": texts/" + name + " has no valid size");
      std::string text(static_cast<size_t>(cnt), '\0');
      if (cnt > 0)
        check(H5Dread(ds, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) >= 0,
              h5path, std::string("reading texts/") + name);
      d.texts[name] = std::move(text);
    }
  }
  const double nbd = d.attributes["blocks"];
  if (!(nbd >= 0 && nbd <= 1e6) || nbd != std::floor(nbd))
    throw IoError(h5path + ": 'blocks' attribute is not a block count");
  const int nb = static_cast<int>(nbd);
  d.attributes.erase("blocks");  // the file's layout, not one of the writer's attributes
  auto size_attr = [&](hid_t g, const std::string& gname, const char* key) {
    H5Handle a(H5Aopen(g, key, H5P_DEFAULT), H5Aclose);
    check(a >= 0, h5path, gname + " has no '" + key + "'");
    double v = 0;
    check(H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0, h5path, "reading " + gname + "/" + key);
    if (!(v >= 1 && v <= 1e8) || v != std::floor(v))
      throw IoError(h5path + ": " + gname + "/" + key + " is not a cell count");
    return static_cast<int>(v);
  };
  for (int b = 0; b < nb; ++b) {
    const std::string gname = "block" + std::to_string(b);
    H5Handle g(H5Gopen2(f, gname.c_str(), H5P_DEFAULT), H5Gclose);
    check(g >= 0, h5path, "opening group " + gname);
    BlockData k;
    k.ni = size_attr(g, gname, "ni");
    k.nj = size_attr(g, gname, "nj");
    const size_t cells = static_cast<size_t>(k.ni) * k.nj;
    const size_t nodes = static_cast<size_t>(k.ni + 1) * (k.nj + 1);
    hsize_t n = 0;
    check(H5Gget_num_objs(g, &n) >= 0, h5path, "listing " + gname);
    for (hsize_t o = 0; o < n; ++o) {
      char name[256] = {0};
      check(H5Gget_objname_by_idx(g, o, name, sizeof name) >= 0, h5path, "listing " + gname);
      const std::string nm = name;
      H5Handle ds(H5Dopen2(g, name, H5P_DEFAULT), H5Dclose);
      check(ds >= 0, h5path, "opening dataset " + gname + "/" + nm);
      H5Handle sp(H5Dget_space(ds), H5Sclose);
      check(sp >= 0, h5path, "reading the shape of " + gname + "/" + nm);
      const hssize_t cnt = H5Sget_simple_extent_npoints(sp);
      const bool node = nm == "x" || nm == "y";
      const size_t want = node ? nodes : cells;
      if (cnt < 0 || static_cast<size_t>(cnt) != want)
        throw IoError(h5path + ": " + gname + "/" + nm + " has " + std::to_string(cnt) +
                      " values, the block " + std::to_string(k.ni) + " x " + std::to_string(k.nj) +
                      " needs " + std::to_string(want));
      std::vector<double> v(want);
      check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0, h5path,
            "reading " + gname + "/" + nm);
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

}  // namespace

std::string file_image(const std::string& h5path, const FileData& d) {
  quiet_hdf5();
  std::string image;
  {
    // The user block is reserved in the file's address space; the core
    // driver's image leaves it out (the superblock comes first), so it is
    // put in front of the image here.
    H5Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    check(fcpl >= 0 && H5Pset_userblock(fcpl, kUserBlock) >= 0, h5path, "setting the user block");
    H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    check(fapl >= 0 && H5Pset_fapl_core(fapl, 1 << 20, 0) >= 0, h5path,
          "choosing the in-memory driver");
    // The core driver never touches this name; it only identifies the file.
    const std::string mem = h5path + ".image";
    H5Handle f(H5Fcreate(mem.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose);
    check(f >= 0, h5path, "creating the file image");
    write_contents(f, h5path, d);
    check(H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0, h5path, "flushing the file image");
    const ssize_t n = H5Fget_file_image(f, nullptr, 0);
    check(n > 0, h5path, "sizing the file image");
    image.assign(kUserBlock + static_cast<size_t>(n), '\0');
    check(H5Fget_file_image(f, image.data() + kUserBlock, static_cast<size_t>(n)) == n, h5path,
          "copying the file image");
  }
  put_user_block(image);
  return image;
}

void write_file(const std::string& h5path, const FileData& d, bool xdmf) {
  write_file_atomic(h5path, file_image(h5path, d));
  if (xdmf) {
    std::filesystem::path p(h5path);
    write_file_atomic(p.replace_extension(".xdmf").string(),
                      xdmf_text(std::filesystem::path(h5path).filename().string(), d));
  }
}

ImageCheck check_image(const std::string& bytes, const std::string& h5path) {
  if (bytes.compare(0, sizeof kMagic - 1, kMagic) == 0) {
    if (bytes.size() < kUserBlock)
      throw IoError(h5path + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
    const std::string ub = bytes.substr(0, kUserBlock);
    const std::string size = block_value(ub, "bytes"), crc = block_value(ub, "crc32");
    if (size.empty() || crc.empty())
      throw IoError(h5path + ": damaged header (no size or checksum in its user block)");
    if (size != std::to_string(bytes.size()))
      throw IoError(h5path + ": truncated or extended: " + std::to_string(bytes.size()) +
                    " bytes, written with " + size);
    const size_t digits = ub.find("\ncrc32 ") + 7;
    uint32_t c = crc32(bytes.data(), digits);
    c = crc32("00000000", 8, c);
    c = crc32(bytes.data() + digits + 8, bytes.size() - digits - 8, c);
    const std::string got = hex32(c);
    if (got != crc)
      throw IoError(h5path + ": checksum mismatch (crc32 " + got + ", written " + crc +
                    "): the file is damaged");
    return ImageCheck::Verified;
  }
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kHdf5Signature, 8) == 0)
    return ImageCheck::NoChecksum;
  throw IoError(h5path +
                ": not a field file of osprey (no osprey header; damaged or another format)");
}

FileData read_image(const std::string& bytes, const std::string& h5path) {
  quiet_hdf5();
  H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  check(fapl >= 0 && H5Pset_fapl_core(fapl, 1 << 20, 0) >= 0, h5path,
        "choosing the in-memory driver");
  // A checked file is passed as the core driver's image, without the user block.
  const size_t skip = check_image(bytes, h5path) == ImageCheck::Verified ? kUserBlock : 0;
  check(H5Pset_file_image(fapl, const_cast<char*>(bytes.data()) + skip, bytes.size() - skip) >= 0,
        h5path, "passing the file image");
  const std::string mem = h5path + ".image";
  H5Handle f(H5Fopen(mem.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose);
  check(f >= 0, h5path, "opening");
  return read_contents(f, h5path);
}

FileData read_file(const std::string& h5path) {
  if (!std::filesystem::exists(h5path)) throw IoError(h5path + ": file not found");
  return read_image(read_file_bytes(h5path), h5path);
}

}  // namespace osprey::io
