#include "Resume.hpp"

#include <signal.h>

#include <atomic>
#include <mutex>

namespace sphdem::coupling {
namespace {

std::atomic<std::uint64_t> resumes{0};
struct sigaction previous {};

extern "C" void onContinue(int sig, siginfo_t* info, void* context) {
  resumes.fetch_add(1, std::memory_order_relaxed);  // lock-free: async-signal-safe
  if (previous.sa_flags & SA_SIGINFO) {
    if (previous.sa_sigaction) previous.sa_sigaction(sig, info, context);
  } else if (previous.sa_handler != SIG_DFL && previous.sa_handler != SIG_IGN &&
             previous.sa_handler) {
    previous.sa_handler(sig);
  }
}

}  // namespace

void watchForResume() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa {};
    sa.sa_sigaction = onContinue;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_SIGINFO | SA_RESTART;
    sigaction(SIGCONT, &sa, &previous);
  });
}

std::uint64_t resumeCount() { return resumes.load(std::memory_order_relaxed); }

}  // namespace sphdem::coupling
