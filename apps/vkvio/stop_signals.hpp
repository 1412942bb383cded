// SPDX-License-Identifier: BSD-3-Clause
// SIGINT/SIGTERM/SIGHUP (a closed terminal or ssh session) during a long command: the first asks the run to stop
// cleanly (the pipeline finishes the frames it holds, the partial results are written and marked interrupted); a second
// one ends the process at once. The handler only sets flags: everything else happens on the feeding thread.
#pragma once

#include <atomic>
#include <csignal>
#include <string>

namespace vkvio::app {

/// Installs the handlers for its lifetime (one at a time), restoring the previous ones after.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Set by the first signal; hand it to pipeline::RunCallbacks::stop.
  [[nodiscard]] const std::atomic<bool>* flag() const;
  /// The signal that asked to stop, 0 when none.
  [[nodiscard]] int signal_number() const;
  /// Whether a signal asked to stop.
  [[nodiscard]] bool stop_requested() const { return signal_number() != 0; }
  /// After the command wrote what there is: prints "interrupted by signal N (NAME) after WHAT" and
  /// throws ExitStatus{128 + N}, the shell's convention for a process ended by signal N.
  [[noreturn]] void exit_interrupted(const std::string& what) const;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
  struct sigaction previous_hup_ {};
};

}  // namespace vkvio::app
