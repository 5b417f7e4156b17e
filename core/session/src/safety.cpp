#include <humanpt/session/safety.hpp>

#include <atomic>
#include <csignal>
#include <cstring>

namespace humanpt {

const std::string& RobotStopGuard::stop() {
  if (stopped_) return error_;
  stopped_ = true;
  try {
    robot_->stop();
  } catch (const std::exception& e) {
    error_ = std::string("stop() threw: ") + e.what();
  } catch (...) {
    error_ = "stop() threw an unknown exception";
  }
  return error_;
}

namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
std::atomic<int> g_received{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free flag");
struct sigaction g_previous[3];

// Internal linkage on purpose: an extern "C" name here would be interposed by any function of the
// same name in the executable (the robot server's handler was), and the scope would install that one.
void session_stop_signal(int sig) {
  int none = 0;
  if (!g_received.compare_exchange_strong(none, sig)) {
    // Second signal: the operator insists. Default action now (the robot's watchdog holds the arm).
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

SignalScope::SignalScope() {
  g_received = 0;
  struct sigaction sa {};
  sa.sa_handler = session_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // plugins' blocking reads go on; the loop sees the flag within a cycle
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &sa, &g_previous[i]);
}

SignalScope::~SignalScope() {
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &g_previous[i], nullptr);
}

int SignalScope::received() { return g_received.load(); }

std::string SignalScope::name(int s) {
  switch (s) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(s);
  }
}

}  // namespace humanpt
