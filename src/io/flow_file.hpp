// HDF5 field files: `flow.h5` with an `.xdmf` description that ParaView opens,
// and restart checkpoints. Host-side plain structs in, files out; every file is
// written under a temporary name and renamed when complete.
//
// Layout of a flow/checkpoint file: one group per block, "/block<k>", with
// datasets "x", "y" (nodes, (nj+1) x (ni+1)) and one dataset per cell field
// (nj x ni), i fastest; file attributes hold scalars (iteration, mach, ...).
#pragma once
#include <map>
#include <string>
#include <vector>

namespace osprey::io {

struct BlockData {
  std::string name;
  int ni = 0, nj = 0;
  std::vector<double> x, y;  // nodes, i fastest (may be empty for checkpoints)
  std::vector<std::pair<std::string, std::vector<double>>> cell_fields;  // ni*nj each
};

struct FileData {
  std::vector<BlockData> blocks;
  std::map<std::string, double> attributes;
  std::map<std::string, std::string> text_attributes;  // short, informational (not read back)
  // Longer texts that are read back (a checkpoint's history.csv): 1-D byte
  // datasets "/texts/<name>" (attributes are limited to 64 KiB).
  std::map<std::string, std::string> texts;
};

// Writes `h5path` and, when `xdmf` is set, `h5path` with the extension .xdmf,
// each atomically (core/atomic_file.hpp). Fields named "velocity_x"/"velocity_y"
// also appear as one XDMF vector "velocity". The HDF5 file carries its size and
// CRC-32 in its user block (flow_file.cpp), checked by every read.
void write_file(const std::string& h5path, const FileData& data, bool xdmf);

// The bytes write_file writes (HDF5 built in memory, user block filled in).
std::string file_image(const std::string& h5path, const FileData& data);

// The XDMF description of `d` (block names, sizes and cell field names; the
// values are not used) for the HDF5 file named `h5name`.
std::string xdmf_text(const std::string& h5name, const FileData& d);

// Integrity of a file's bytes: Verified (size and CRC-32 of the user block
// match), NoChecksum (a plain HDF5 file, as written before the checksums).
// Throws IoError naming the file for a truncated, damaged or foreign file.
enum class ImageCheck { Verified, NoChecksum };
ImageCheck check_image(const std::string& bytes, const std::string& h5path);

// Reads a file written by write_file (all cell fields) after check_image.
// Throws IoError naming the file and the missing or inconsistent item.
FileData read_file(const std::string& h5path);
// The same from the file's bytes (`h5path` names it in messages).
FileData read_image(const std::string& bytes, const std::string& h5path);

}  // namespace osprey::io
