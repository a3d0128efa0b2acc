// The local backend of `cddr sweep`: a pool of worker processes on this
// machine, each `cddr sweep run-case DIR --index I` (the program's own
// path, /proc/self/exe), so a case that crashes or hangs costs its own
// process only: the pool records it (crash, timeout) and goes on.
#pragma once

#include <string>
#include <vector>

namespace cddr::sweep {

struct LocalOptions {
  int jobs = 0;               ///< worker processes; <= 0: the number of cores
  double case_timeout_s = 0;  ///< > 0: a case running longer is killed (failure_kind "timeout")
  bool quiet = false;         ///< no progress output
  /// The program the workers run (default: /proc/self/exe).
  std::string program;
};

struct LocalResult {
  int ran = 0, completed = 0, failed = 0;
  bool interrupted = false;   ///< SIGINT/SIGTERM stopped the sweep
  double wall_time_s = 0;
};

/// Runs the cases `indices` of DIR's plan (sweep_plan.json written) with
/// `options.jobs` workers. Progress on stderr: a bar with done, failed and
/// running counts and an ETA on a terminal, plain lines otherwise. SIGINT
/// or SIGTERM: no more cases start, the running ones are sent SIGTERM (they
/// end their run and record it as interrupted; one that has not ended after
/// 10 s is killed and recorded so by the pool), and the function returns. A
/// second signal kills the workers at once.
LocalResult runLocal(const std::string& dir, const std::vector<int>& indices, const LocalOptions& options);

/// The number of cores (sysconf), at least 1.
int coreCount();

}  // namespace cddr::sweep
