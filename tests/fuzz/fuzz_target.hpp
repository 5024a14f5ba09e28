// What every fuzz target shares (tests/fuzz/README.md). A target is one
// libFuzzer entry point, LLVMFuzzerTestOneInput, that feeds the bytes to one
// reader; it runs under libFuzzer (clang) or under mutation_driver.cpp.
//
// The contract a reader is held to: for any bytes it returns a result that
// satisfies the target's checks, or throws osprey's InputError or IoError.
// Anything else is a finding: a sanitizer report, another exception (it
// escapes the target; the mutation driver and libFuzzer report it with the
// input), a failed FUZZ_CHECK (a result the reader should have refused), a
// hang (per-input time limit) or unbounded memory.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace osprey::fuzz {

// OSPREY_FUZZ_VERBOSE=1: print the errors readers give (to see whether a
// seed is accepted: OSPREY_FUZZ_VERBOSE=1 fuzz_NAME FILE).
inline bool verbose() {
  static const bool v = std::getenv("OSPREY_FUZZ_VERBOSE") != nullptr;
  return v;
}

// Runs `read`; osprey's own errors are the expected answer to bad input.
template <class F>
void expect_reader_errors(F&& read) {
  try {
    read();
    if (verbose()) std::fprintf(stderr, "accepted\n");
  } catch (const InputError& e) {
    if (verbose()) std::fprintf(stderr, "InputError: %s\n", e.what());
  } catch (const IoError& e) {
    if (verbose()) std::fprintf(stderr, "IoError: %s\n", e.what());
  }
}

[[noreturn]] inline void check_failed(const char* cond, const std::string& what, const char* file,
                                      int line) {
  std::fprintf(stderr, "FUZZ_CHECK failed at %s:%d: %s: %s\n", file, line, cond, what.c_str());
  std::abort();
}

// Runs `f`, which must succeed: refusing here (a file the reader's own writer
// produced, the run record of an accepted case) is a finding, not an answer.
template <class F>
auto must_accept(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::runtime_error& e) {  // InputError, IoError
    check_failed(what, e.what(), __FILE__, __LINE__);
  }
}

// The bytes as text (readers take std::string; NUL bytes included).
inline std::string text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// For readers that take a path: the input written to one file per process,
// rewritten for every input (a memory-backed temporary where there is one).
class InputFile {
 public:
  // `tag` tells apart the files of one process.
  explicit InputFile(const std::string& tag = "in") {
    const char* dir = std::getenv("TMPDIR");
    std::string d = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (dir ? dir : "/tmp");
    path_ = d + "/osprey_fuzz_" + std::to_string(::getpid()) + "." + tag;
  }
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& write(const uint8_t* data, size_t size) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
      std::perror(path_.c_str());
      std::abort();  // the harness, not the reader, failed
    }
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace osprey::fuzz

// A property of an accepted input that the reader must guarantee.
#define FUZZ_CHECK(cond, what) \
  ((cond) ? (void)0 : ::osprey::fuzz::check_failed(#cond, (what), __FILE__, __LINE__))
