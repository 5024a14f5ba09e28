#include "driver/interrupt.hpp"

#include <time.h>

#include <csignal>
#include <cstring>

#include "kernels/parallel.hpp"

namespace osprey::driver {
namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile long long g_first_ns = 0;  // when the first signal came (CLOCK_MONOTONIC)

long long now_ns() {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

// Only async-signal-safe calls here. A second signal ends the process at once,
// unless it follows the first within a second: `timeout` and some batch
// systems signal the process and then its whole process group, which would
// otherwise kill the run before it writes its checkpoint.
extern "C" void record_signal(int sig) {
  if (g_signal == 0) {
    g_signal = sig;
    g_first_ns = now_ns();
    return;
  }
  if (now_ns() - g_first_ns > 1000000000LL) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

void install_stop_handlers() {
  for (int sig : {SIGTERM, SIGINT}) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = record_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}

int stop_signal(bool collective) {
  const int mine = static_cast<int>(g_signal);
  return collective ? par::max(mine) : mine;
}

void request_stop(int sig) {
  g_signal = sig;
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    default:
      return "signal " + std::to_string(sig);
  }
}

}  // namespace osprey::driver
