#include "atomic_file.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "error.hpp"

namespace osprey {

std::string temp_name_for(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

void commit_temp_file(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw IoError(path + ": cannot rename from " + tmp + ": " + std::strerror(errno));
}

void write_file_atomic(const std::string& path, const std::string& content) {
  std::string tmp = temp_name_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path + ": cannot open " + tmp + " for writing");
    out << content;
    out.flush();
    if (!out) throw IoError(path + ": write failed");
  }
  commit_temp_file(tmp, path);
}

}  // namespace osprey
