#include "sweeps/stop_signal.hpp"

#include <csignal>
#include <stdexcept>

namespace ctrlsweep {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_installed{false};
struct sigaction g_previous_int, g_previous_term, g_previous_usr1;

extern "C" void on_stop_signal(int signal_number) {
  if (g_stop.exchange(true)) {
    // The same signal twice (Ctrl-C pressed again) means it: die by it. Another signal
    // (a batch system's TERM after its warning USR1, or both at once) is the same stop.
    if (g_signal.load() == signal_number) {
      std::signal(signal_number, SIG_DFL);
      std::raise(signal_number);
    }
    return;
  }
  g_signal.store(signal_number);
}

}  // namespace

StopSignal::StopSignal() {
  if (g_installed.exchange(true)) throw std::logic_error("only one StopSignal at a time");
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
  sigaction(SIGUSR1, &action, &g_previous_usr1);
}

StopSignal::~StopSignal() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  sigaction(SIGUSR1, &g_previous_usr1, nullptr);
  g_installed.store(false);
}

const std::atomic<bool>& StopSignal::flag() const { return g_stop; }
int StopSignal::signal_number() const { return g_signal.load(); }

}  // namespace ctrlsweep
