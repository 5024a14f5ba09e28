// Orderly stops on SIGTERM and SIGINT (a batch system's time limit, Ctrl-C):
// the handler only records the signal; the loops poll it at the end of every
// cycle or real step, write their checkpoint, history and summary (marked
// interrupted) and throw osprey::Interrupted, which main() turns into the
// exit code 128 + signal (143, 130). A second signal more than a second after
// the first ends the process at once (Ctrl-C twice).
#pragma once
#include <string>

namespace osprey::driver {

// Installs the handlers (once per process; main() does it).
void install_stop_handlers();

// The stop signal received so far (0: none). `collective`: every rank of the
// case communicator calls it at the same point and all get the same answer
// (a signal that reached one rank stops them all at the same cycle).
int stop_signal(bool collective);

// For tests: behave as if `sig` had been received.
void request_stop(int sig);

// "SIGTERM", "SIGINT", ...
std::string signal_name(int sig);

}  // namespace osprey::driver
