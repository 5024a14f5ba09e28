#include "driver/interrupt.hpp"

#include <csignal>
#include <cstring>

#include "kernels/parallel.hpp"

namespace osprey::driver {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void record_signal(int sig) {
  if (g_signal == 0) g_signal = sig;
}

}  // namespace

void install_stop_handlers() {
  for (int sig : {SIGTERM, SIGINT}) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = record_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;  // the second signal gets the default action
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
