#include "sweep_local.hpp"

#include "sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <thread>

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace cddr::sweep {
namespace {

/// How many stop signals the pool has had (SIGINT, SIGTERM, SIGHUP).
std::atomic<int> g_stops{0};
extern "C" void onPoolSignal(int) { g_stops.fetch_add(1); }

/// A running worker.
struct Worker {
  int index = 0;
  std::string id;
  Clock::time_point started;
  bool timed_out = false, interrupted = false;
  std::string log;  ///< its stdout and stderr (outside any case folder)
};

/// The pool's signal handlers while it runs; the earlier ones put back after.
class PoolSignals {
 public:
  PoolSignals() {
    g_stops.store(0);
    struct sigaction sa {};
    sa.sa_handler = onPoolSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &m_int);
    sigaction(SIGTERM, &sa, &m_term);
    sigaction(SIGHUP, &sa, &m_hup);
  }
  ~PoolSignals() {
    sigaction(SIGINT, &m_int, nullptr);
    sigaction(SIGTERM, &m_term, nullptr);
    sigaction(SIGHUP, &m_hup, nullptr);
  }

 private:
  struct sigaction m_int {}, m_term {}, m_hup {};
};

std::string programPath(const LocalOptions& o) {
  if (!o.program.empty()) return o.program;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this program (/proc/self/exe) to start the workers: " + ec.message());
  return exe.string();
}

pid_t launch(const std::string& program, const std::string& dir, int index, const std::string& log) {
  const std::string idx = std::to_string(index);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start a worker: fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Its own process group: a Ctrl-C at the terminal reaches the pool
    // only, which then asks each worker to stop exactly once.
    ::setpgid(0, 0);
    // The worker: its output to its log; the default signal handling (the
    // run's own stop handler is installed by `cddr run`'s code).
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigaction(SIGINT, &dfl, nullptr);
    sigaction(SIGTERM, &dfl, nullptr);
    sigaction(SIGHUP, &dfl, nullptr);
    const char* argv[] = {program.c_str(), "sweep", "run-case", dir.c_str(), "--index", idx.c_str(), nullptr};
    ::execv(program.c_str(), const_cast<char* const*>(argv));
    std::fprintf(stderr, "cddr sweep: cannot run '%s': %s\n", program.c_str(), std::strerror(errno));
    ::_exit(127);
  }
  return pid;
}

/// The case folder of a worker that did not write its own: its temporary
/// folder (what it wrote before it died) or a new one, with the pool's
/// record of what happened.
void recordForWorker(const std::string& dir, const Worker& w, pid_t pid, int exit_status, const std::string& kind,
                     double wall) {
  const std::string temp = caseTempDir(dir, w.id, hostName(), pid);
  std::error_code ec;
  fs::create_directories(temp, ec);
  // What the worker was writing when it died is incomplete: its ".part"
  // files go (its finished files and its log stay).
  std::vector<fs::path> parts;
  for (const auto& e : fs::recursive_directory_iterator(temp, ec))
    if (e.path().extension() == ".part") parts.push_back(e.path());
  for (const fs::path& p : parts) fs::remove(p, ec);
  CaseRecord r;
  r.index = w.index;
  r.exit_status = exit_status;
  r.failure_kind = kind;
  r.wall_time_s = wall;
  r.host = hostName();
  writeFileAtomically((fs::path(temp) / kCaseFile).string(), caseRecordJson(r));
  publishCase(temp, caseDir(dir, w.id));
}

void moveLog(const std::string& log, const std::string& case_dir) {
  std::error_code ec;
  if (fs::exists(log, ec) && fs::file_size(log, ec) == 0) {
    fs::remove(log, ec);
    return;
  }
  if (fs::is_directory(case_dir, ec)) fs::rename(log, fs::path(case_dir) / "worker.log", ec);
  if (ec) fs::remove(log, ec);
}

class Progress {
 public:
  Progress(const std::string& name, int total, bool quiet)
      : m_name(name), m_total(total), m_quiet(quiet), m_tty(!quiet && ::isatty(STDERR_FILENO)), m_start(Clock::now()) {}

  void caseDone(const std::string& id, const std::string& outcome, int done, int failed, int running) {
    if (m_quiet) return;
    if (m_tty) return bar(done, failed, running);
    std::fprintf(stderr, "cddr sweep: %s: case %s %s (%d/%d done, %d failed, %d running%s)\n", m_name.c_str(),
                 id.c_str(), outcome.c_str(), done, m_total, failed, running, eta(done).c_str());
  }
  void bar(int done, int failed, int running) {
    if (!m_tty) return;
    const int width = 30, filled = m_total ? width * done / m_total : width;
    std::string b(static_cast<std::size_t>(filled), '#');
    b.resize(width, '.');
    std::fprintf(stderr, "\r  %s [%s] %d/%d done, %d failed, %d running%s   ", m_name.c_str(), b.c_str(), done,
                 m_total, failed, running, eta(done).c_str());
  }
  void end() {
    if (m_tty) std::fprintf(stderr, "\n");
  }

 private:
  std::string eta(int done) const {
    if (done == 0 || done >= m_total) return "";
    const double wall = std::chrono::duration<double>(Clock::now() - m_start).count();
    char buf[48];
    std::snprintf(buf, sizeof buf, ", about %.0f s left", wall / done * (m_total - done));
    return buf;
  }
  std::string m_name;
  int m_total;
  bool m_quiet, m_tty;
  Clock::time_point m_start;
};

}  // namespace

int coreCount() {
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

LocalResult runLocal(const std::string& dir, const std::vector<int>& indices, const LocalOptions& o) {
  const Plan plan = loadPlan(dir);
  const std::string program = programPath(o);
  const int jobs = o.jobs > 0 ? o.jobs : coreCount();
  const auto start = Clock::now();
  LocalResult result;
  std::deque<int> todo(indices.begin(), indices.end());
  std::map<pid_t, Worker> running;
  Progress progress(plan.name, static_cast<int>(indices.size()), o.quiet);
  PoolSignals signals;
  Clock::time_point stopAsked{};
  bool stopSent = false, killSent = false;

  while (!todo.empty() || !running.empty()) {
    const int stops = g_stops.load();
    if (stops > 0 && !stopSent) {  // the first signal: stop launching, ask the workers to stop
      result.interrupted = true;
      stopSent = true;
      stopAsked = Clock::now();
      todo.clear();
      for (auto& [pid, w] : running) {
        w.interrupted = true;
        ::kill(pid, SIGTERM);
      }
      if (!o.quiet) std::fprintf(stderr, "\ncddr sweep: stopping: %zu running cases asked to stop\n", running.size());
    }
    // A second signal, or workers that did not stop within 10 s: kill them.
    if (stopSent && !killSent && (stops > 1 || Clock::now() - stopAsked > std::chrono::seconds(10))) {
      killSent = true;
      for (auto& [pid, w] : running) ::kill(pid, SIGKILL);
    }
    while (!todo.empty() && static_cast<int>(running.size()) < jobs) {
      const Plan::PlanCase& c = plan.cases.at(static_cast<std::size_t>(todo.front()));
      todo.pop_front();
      Worker w;
      w.index = c.index;
      w.id = c.id;
      w.started = Clock::now();
      w.log = (fs::path(casesDir(dir)) / ("." + c.id + ".worker.log")).string();
      // A rerun (--resume) starts from nothing: the worker's record is then
      // the only one there can be.
      std::error_code ec;
      fs::remove_all(caseDir(dir, c.id), ec);
      running[launch(program, dir, c.index, w.log)] = w;
      progress.bar(result.ran, result.failed, static_cast<int>(running.size()));
    }
    // Timeouts.
    if (o.case_timeout_s > 0)
      for (auto& [pid, w] : running)
        if (!w.timed_out && std::chrono::duration<double>(Clock::now() - w.started).count() > o.case_timeout_s) {
          w.timed_out = true;
          ::kill(pid, SIGKILL);
        }
    // Reap what ended.
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0 || !running.count(pid)) {
      // 5 ms: a finished case waits at most that for its successor (under
      // 1 % of a 1 s case), at a negligible cost of the pool's own CPU.
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    const Worker w = running[pid];
    running.erase(pid);
    const double wall = std::chrono::duration<double>(Clock::now() - w.started).count();
    const std::string cdir = caseDir(dir, w.id);
    std::optional<CaseRecord> own;
    std::error_code ec;
    // The case's earlier folder was removed at launch: a record now is the worker's.
    if (WIFEXITED(status) && fs::exists(fs::path(cdir) / kCaseFile, ec)) {
      own = loadCaseRecord(cdir);  // the worker recorded its case
    } else {
      // Killed, crashed, or gone without a record (it could not read the plan).
      const std::string kind = w.timed_out       ? "timeout"
                               : w.interrupted  ? "interrupted"
                               : WIFSIGNALED(status) ? "crash"
                                                     : "worker_failed";
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      recordForWorker(dir, w, pid, code, kind, wall);
      own = loadCaseRecord(cdir);
    }
    moveLog(w.log, cdir);
    ++result.ran;
    std::string outcome = "completed";
    if (own && own->completed()) ++result.completed;
    else {
      ++result.failed;
      outcome = "failed (" + (own ? own->failure_kind : std::string("?")) + ")";
    }
    progress.caseDone(w.id, outcome, result.ran, result.failed, static_cast<int>(running.size()));
  }
  progress.end();
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace cddr::sweep
