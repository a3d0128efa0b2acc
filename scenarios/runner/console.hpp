// The program's console: the stop signals, the progress line of a run and
// the pre-flight's printed form, shared by the subcommands.
#pragma once

#include <cddr/preflight.hpp>

#include <chrono>
#include <string>

namespace cddr::cli {

/// Installs one-shot handlers for SIGINT, SIGTERM and SIGHUP: the first asks
/// the run to stop (stopSignal() turns non-zero; the run ends within an
/// integrator step, or a pre-flight sample, with the outputs up to there
/// written), a second one kills the program at once.
void installStopHandlers();
/// The signal that asked the program to stop, or 0.
int stopSignal();
/// "SIGINT", "SIGTERM", "SIGHUP" or "a signal".
const char* signalName(int sig);

/// Prints the pre-flight result to stderr; `lead` ("cddr: warning: " or
/// "cddr: ") before a failure, `hint` after it. Nothing when it passed.
void printPreflight(const PreflightReport& r, const char* lead, const char* hint);

/// The progress of one run on stderr, with an ETA from the simulated-time
/// rate so far: on a terminal a line rewritten in place every 0.1 s,
/// otherwise (a log, a batch job) a plain line every 5 s of wall time.
class Progress {
 public:
  /// `every_s` < 0: the defaults above; `quiet`: nothing.
  Progress(std::string name, double duration_s, bool quiet, double every_s);
  /// At a row at simulated time t_s: prints when due.
  void at(double t_s);
  /// Clears the line a terminal shows (before the run's summary).
  void clear() const;
  bool terminal() const { return m_tty; }

 private:
  std::string m_name;
  double m_duration_s;
  bool m_quiet, m_tty;
  double m_every_s;
  std::chrono::steady_clock::time_point m_started, m_last;
};

}  // namespace cddr::cli
