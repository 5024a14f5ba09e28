#include "io/record_file.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "core/checksum.hpp"
#include "core/error.hpp"

namespace osprey::io {
namespace {

constexpr int kChecksumFrom = 3;  // first format with the crc32 record
const char kCrcName[] = "crc32";

void put(std::string& out, const std::string& name, const std::string& data) {
  const uint64_t n = name.size(), d = data.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += name;
  out.append(reinterpret_cast<const char*>(&d), sizeof d);
  out += data;
}

}  // namespace

std::string pack_records(const std::string& magic, int format,
                         const std::vector<std::pair<std::string, std::string>>& records) {
  std::string out = magic + std::to_string(format) + "\n";
  for (const auto& [name, data] : records) {
    if (format >= kChecksumFrom && name == kCrcName)
      throw std::logic_error("pack_records: the record name 'crc32' is the checksum's");
    put(out, name, data);
  }
  if (format >= kChecksumFrom) put(out, kCrcName, hex32(crc32(out)));
  return out;
}

RecordFile parse_records(const std::string& bytes, const std::string& path,
                         const std::string& magic, int max_format) {
  if (bytes.compare(0, magic.size(), magic) != 0)
    throw InputError(path + ": not a " + magic.substr(0, magic.find_last_not_of('-') + 1) +
                     " file of osprey (wrong header)");
  const size_t eol = bytes.find('\n', magic.size());
  const std::string fmt = eol == std::string::npos || eol - magic.size() > 6
                              ? std::string()
                              : bytes.substr(magic.size(), eol - magic.size());
  RecordFile r;
  for (int f = 1; f <= max_format; ++f)
    if (fmt == std::to_string(f)) r.format = f;
  if (r.format == 0)
    throw InputError(path + ": format '" + fmt + "' (this osprey reads formats 1 to " +
                     std::to_string(max_format) + ")");
  size_t p = eol + 1;
  auto length = [&](const char* what) {
    uint64_t n = 0;
    if (bytes.size() - p < sizeof n)
      throw IoError(path + ": truncated (in the " + std::string(what) + " of a record)");
    std::memcpy(&n, bytes.data() + p, sizeof n);
    p += sizeof n;
    if (n > bytes.size() - p)
      throw IoError(path + ": truncated or damaged (a record " + what + " of " + std::to_string(n) +
                    " bytes runs past the end)");
    return static_cast<size_t>(n);
  };
  while (p < bytes.size()) {
    const size_t record_start = p;
    const size_t nn = length("name length");
    std::string name = bytes.substr(p, nn);
    p += nn;
    const size_t nd = length("data length");
    if (name == kCrcName && r.format >= kChecksumFrom) {
      const std::string want = bytes.substr(p, nd);
      const std::string got = hex32(crc32(bytes.data(), record_start));
      if (p + nd != bytes.size())
        throw IoError(path + ": damaged (data after the checksum record)");
      if (want != got)
        throw IoError(path + ": checksum mismatch (crc32 " + got + ", written " + want +
                      "): the file is damaged");
      r.verified = true;
      p += nd;
      break;
    }
    if (r.records.count(name)) throw IoError(path + ": damaged (record '" + name + "' twice)");
    r.records[std::move(name)] = bytes.substr(p, nd);
    p += nd;
  }
  if (r.format >= kChecksumFrom && !r.verified)
    throw IoError(path + ": truncated (no checksum record at the end)");
  return r;
}

}  // namespace osprey::io
