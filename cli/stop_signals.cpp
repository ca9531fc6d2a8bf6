// SIGTERM and SIGINT (a farm's preemption, a user's Ctrl-C) stop a run at once and cleanly: the
// signals are blocked in every thread and taken by one waiting thread, which removes the temporaries
// being written and ends the process with 128 + the signal's number (the shell convention farms expect).
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"

namespace deform::cli {
namespace {

pthread_t g_waiter;

// Threads that shared libraries start before main (image and compression libraries' pools) do not
// inherit the mask, and a signal the kernel hands to one of them was lost where the disposition was
// SIG_IGN (a background job of a non-interactive shell ignores SIGINT): a run went on to exit 0.
// The handler there forwards the signal to the waiting thread, which has it blocked and takes it.
void forward_to_waiter(int sig) { pthread_kill(g_waiter, sig); }

}  // namespace

void install_stop_signals() {
  // Blocked before any other thread starts, so every worker inherits the mask and only the waiting
  // thread below receives them (no async-signal-safety limits on what it may do).
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread waiter([set] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    remove_pending_temporaries();
    const char* name = sig == SIGTERM ? "SIGTERM" : "SIGINT";
    std::fprintf(stderr, "deform: stopped by %s; temporaries removed, finished frames kept\n", name);
    std::fflush(stderr);
    ::_exit(128 + sig);
  });
  g_waiter = waiter.native_handle();
  waiter.detach();
  struct sigaction sa {};
  sa.sa_handler = forward_to_waiter;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

}  // namespace deform::cli
