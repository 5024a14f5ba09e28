// The container of Osprey's binary state files (unsteady checkpoint.bin): a
// header line "<magic><format>\n", then records, each a 64-bit little-endian
// name length, the name, a 64-bit data length and the data. From format 3 on
// the last record is "crc32": the CRC-32 (core/checksum.hpp) of every byte
// before that record, as 8 hex digits, so a truncated, extended or damaged
// file is refused before any of it is used. Host-only (fuzzed on its own).
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace osprey::io {

struct RecordFile {
  int format = 0;
  std::map<std::string, std::string> records;
  bool verified = false;  // carried a checksum, and it matched
};

// The file's bytes; a "crc32" record is appended when `format` >= 3.
std::string pack_records(const std::string& magic, int format,
                         const std::vector<std::pair<std::string, std::string>>& records);

// Parses `bytes` (named `path` in errors). Throws InputError for a file of
// another kind or a format outside [1, max_format], IoError for a truncated or
// damaged one (lengths past the end, a repeated record, a wrong checksum).
RecordFile parse_records(const std::string& bytes, const std::string& path,
                         const std::string& magic, int max_format);

}  // namespace osprey::io
