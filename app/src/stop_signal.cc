#include "stop_signal.h"

#include <csignal>

namespace ge::app {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores to it");

extern "C" void OnStopSignal(int signal) {
  g_signal = signal;
  g_stop = true;
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<bool>& StopRequested() { return g_stop; }

int StopExitCode() { return 128 + (g_signal != 0 ? g_signal : SIGINT); }

}  // namespace ge::app
