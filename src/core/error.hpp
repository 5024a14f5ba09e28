// Error types shared by every Osprey module. Plain C++ (no Kokkos): host
// libraries use them too. Each error message names the file, key or cell it is
// about and the reason; the driver prints it and exits non-zero.
#pragma once
#include <stdexcept>
#include <string>

namespace osprey {

// Bad user input: a case file key, a grid file, a command-line argument.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The numerical solution broke down (NaN, negative pressure or density).
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file could not be written or read.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run stopped by SIGTERM or SIGINT after writing its checkpoint and outputs
// (driver/interrupt.hpp); the process exits with 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int sig, const std::string& what) : std::runtime_error(what), sig_(sig) {}
  int signal() const { return sig_; }

 private:
  int sig_ = 0;
};

}  // namespace osprey
