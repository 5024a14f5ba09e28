// Reading a run folder's files in tests (header-only, no Kokkos).
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace osprey::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// history.csv without its wall-clock column (the third): what two runs of
// the same case write alike.
inline std::string history_without_wall(const std::filesystem::path& p) {
  std::istringstream in(slurp(p));
  std::string line, out;
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    out += line.substr(0, b) + line.substr(c) + "\n";
  }
  return out;
}

}  // namespace osprey::test
