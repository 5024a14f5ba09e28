// Writes that never leave a half-written output behind: data goes to a
// temporary name in the same directory, is flushed to the disk (fsync) and is
// renamed over the target only once complete (rename is atomic on POSIX file
// systems). On any failure (a full disk, a missing folder, a read-only file
// system) the temporary file is removed and the previous version of the
// target, if any, stays as it was.
#pragma once
#include <string>

namespace osprey {

// Writes `content` to `path` atomically. Throws IoError naming the file and
// the system's reason (e.g. "No space left on device").
void write_file_atomic(const std::string& path, const std::string& content);

// Temporary sibling name used while `path` is being written.
std::string temp_name_for(const std::string& path);

// Renames `tmp` to `path`, throwing IoError on failure (and removing `tmp`).
void commit_temp_file(const std::string& tmp, const std::string& path);

// The whole content of `path` (binary). Throws IoError naming the file.
std::string read_file_bytes(const std::string& path);

}  // namespace osprey
