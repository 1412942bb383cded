// SPDX-License-Identifier: BSD-3-Clause
#include "stop_signals.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/core.h>

#include "commands.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::app {
namespace {

// A signal handler can only reach globals; both are lock-free atomics (async-signal-safe).
std::atomic<bool> stop_flag{false};
std::atomic<int> stop_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int signal_number) {
  if (stop_signal.exchange(signal_number) != 0) _exit(128 + signal_number);  // the second one: at once
  stop_flag.store(true);
  // The interrupted code may be between a failed call and its read of errno (CheckedFile's
  // write error, a reader's open): a failing write(2) here (stderr closed, a broken pipe) must
  // not change the reason it reports.
  const int saved_errno = errno;
  static const char kMessage[] =
      "\nvkvio: stopping: finishing the frames in the pipeline and writing what there is (again to quit at once)\n";
  const ssize_t ignored = write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
  (void)ignored;
  errno = saved_errno;
}

void install(int signal_number, struct sigaction& previous) {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // the run's reads and waits go on; the feed loop checks the flag
  if (sigaction(signal_number, &action, &previous) != 0) {
    throw make_error("cannot install the handler of signal {}: {}", signal_number, std::strerror(errno));
  }
}

}  // namespace

StopSignals::StopSignals() {
  stop_flag.store(false);
  stop_signal.store(0);
  install(SIGINT, previous_int_);
  install(SIGTERM, previous_term_);
  install(SIGHUP, previous_hup_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  sigaction(SIGHUP, &previous_hup_, nullptr);
}

const std::atomic<bool>* StopSignals::flag() const { return &stop_flag; }

int StopSignals::signal_number() const { return stop_signal.load(); }

void StopSignals::exit_interrupted(const std::string& what) const {
  const int number = signal_number();
  const char* name = number == SIGINT    ? "SIGINT"
                     : number == SIGTERM ? "SIGTERM"
                     : number == SIGHUP  ? "SIGHUP"
                                         : "signal";
  fmt::print(stderr, "interrupted by signal {} ({}) after {}\n", number, name, what);
  throw ExitStatus{128 + number};
}

}  // namespace vkvio::app
