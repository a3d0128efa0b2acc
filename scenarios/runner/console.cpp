// The program's console; see console.hpp.
#include "console.hpp"

#include "run.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace cddr::cli {
namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void onStopSignal(int sig) { g_stop_signal.store(sig); }

}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  // A file size limit (ulimit -f) is a write error of the outputs (EFBIG,
  // failure_kind "output"), not a reason to kill the run without a summary.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGXFSZ, &ignore, nullptr);
}

const char* signalName(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "a signal";
}

int stopSignal() { return g_stop_signal.load(); }

void printPreflight(const PreflightReport& r, const char* lead, const char* hint) {
  if (r.ok()) return;
  std::fprintf(stderr, "%spre-flight: %s; %.1f %% of the %ld reference samples (every %g ms) fail%s\n", lead,
               runner::preflightText(r).c_str(), 100 * r.failedFraction(), r.samples, 1e3 * r.step_s, hint);
}

Progress::Progress(std::string name, double duration_s, bool quiet, double every_s)
    : m_name(std::move(name)),
      m_duration_s(duration_s),
      m_quiet(quiet),
      m_tty(!quiet && isatty(STDERR_FILENO)),
      m_every_s(every_s >= 0 ? every_s : m_tty ? 0.1 : 5.0),
      m_started(std::chrono::steady_clock::now()),
      m_last(m_started) {}

void Progress::at(double t_s) {
  if (m_quiet) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - m_last).count() < m_every_s) return;
  m_last = now;
  const double wall = std::chrono::duration<double>(now - m_started).count();
  const double eta = t_s > 0 ? wall * (m_duration_s - t_s) / t_s : 0.0;
  if (m_tty)
    std::fprintf(stderr, "\r  %s: t = %.3f / %.3f s, %.0f s left   ", m_name.c_str(), t_s, m_duration_s, eta);
  else
    std::fprintf(stderr, "cddr: %s: t = %.3f / %.3f s (%.0f %%), %.0f s elapsed, about %.0f s left\n", m_name.c_str(),
                 t_s, m_duration_s, 100 * t_s / m_duration_s, wall, eta);
}

void Progress::clear() const {
  if (m_tty) std::fprintf(stderr, "\r%70s\r", "");
}

}  // namespace cddr::cli
