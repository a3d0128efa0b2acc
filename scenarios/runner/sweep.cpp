#include "sweep.hpp"

#include "run_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cddr::sweep {
namespace {

const char* kindName(AxisKind k) { return k == AxisKind::Grid ? "grid" : k == AxisKind::Zip ? "zip" : "random"; }

const char* renderModeName(RenderSelection::Mode m) {
  switch (m) {
    case RenderSelection::Mode::None: return "none";
    case RenderSelection::Mode::All: return "all";
    case RenderSelection::Mode::Best: return "best";
    case RenderSelection::Mode::Worst: return "worst";
  }
  return "none";
}

/// stdout and stderr sent to a file for a while (the case's cddr.log), then
/// put back.
class Redirect {
 public:
  explicit Redirect(const std::string& path) {
    std::fflush(stdout);
    std::fflush(stderr);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot write '" + path + "'");
    m_out = ::dup(STDOUT_FILENO);
    m_err = ::dup(STDERR_FILENO);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  ~Redirect() {
    std::fflush(stdout);
    std::fflush(stderr);
    ::dup2(m_out, STDOUT_FILENO);
    ::dup2(m_err, STDERR_FILENO);
    ::close(m_out);
    ::close(m_err);
  }
  Redirect(const Redirect&) = delete;
  Redirect& operator=(const Redirect&) = delete;

 private:
  int m_out = -1, m_err = -1;
};

/// True when the case has a folder whose case.json says it completed (an
/// unreadable record counts as not completed: the case runs again).
bool completedFolder(const std::string& dir, const std::string& id) {
  try {
    const std::optional<CaseRecord> rec = loadCaseRecord(caseDir(dir, id));
    return rec && rec->completed();
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

Plan makePlan(const SweepFile& s, const std::vector<Case>& cases) {
  Plan p;
  p.name = s.name;
  p.description = s.description;
  p.sweep_file = s.source_file;
  p.base = s.base;
  p.set = s.set;
  for (const Axis& a : s.axes) p.axes.push_back({a.key, kindName(a.kind)});
  for (const Case& c : cases) p.cases.push_back({c.index, c.id, c.overrides, c.values, c.render});
  p.render_mode = renderModeName(s.render.mode);
  p.render_count = s.render.count;
  p.render_by = s.render.by;
  p.render_higher_is_better = s.render.higher_is_better;
  p.plots = s.plots;
  p.scatter = s.scatter;
  return p;
}

void startSweepFolder(runner::OutputFolder& folder, const Plan& plan) {
  const std::string& dir = folder.dir();
  // The earlier sweep's listed outputs go, its Slurm record (kSlurmDir)
  // among them, which would otherwise make this a Slurm sweep.
  folder.prepare();
  std::error_code ec;
  fs::create_directories(casesDir(dir), ec);
  if (ec) throw std::runtime_error("cannot create '" + casesDir(dir) + "': " + ec.message());
  writeFileAtomically((fs::path(dir) / kPlanFile).string(), planJson(plan));
}

void startSweepFolder(const std::string& dir, const Plan& plan) {
  runner::OutputFolder folder(dir, runner::FolderKind::Sweep, sweepOutputs(), false);
  startSweepFolder(folder, plan);
}

CaseRecord caseRecordFor(int index, int exit_status, const std::string& run_dir, double wall) {
  CaseRecord r;
  r.index = index;
  r.exit_status = exit_status;
  r.wall_time_s = wall;
  r.host = hostName();
  switch (exit_status) {
    case 0: break;
    case 1: {  // failed part-way: the run says why
      r.failure_kind = "failed";
      std::error_code ec;
      const fs::path summary = fs::path(run_dir) / runfiles::kSummary;
      if (fs::exists(summary, ec)) {
        try {
          const std::string kind = runfiles::loadSummary(summary.string()).failure_kind;
          if (!kind.empty()) r.failure_kind = kind;
        } catch (const std::exception&) {
        }
      }
      break;
    }
    case 2: r.failure_kind = "rejected"; break;
    case 3: r.failure_kind = "rendering"; break;
    default: r.failure_kind = "exit_" + std::to_string(exit_status); break;
  }
  return r;
}

void publishCase(const std::string& temp, const std::string& final_dir) {
  std::error_code ec;
  if (fs::exists(final_dir, ec)) {
    const std::string old = temp + ".old";
    fs::rename(final_dir, old, ec);
    if (ec) throw std::runtime_error("cannot move '" + final_dir + "' aside: " + ec.message());
    fs::remove_all(old, ec);
  }
  fs::rename(temp, final_dir, ec);
  if (ec) throw std::runtime_error("cannot rename '" + temp + "' to '" + final_dir + "': " + ec.message());
}

int runCases(const std::string& dir, int first, int count, const RunCaseFn& run, const std::function<bool()>& stop,
             bool skip_completed) {
  const Plan plan = loadPlan(dir);
  const int n = static_cast<int>(plan.cases.size());
  if (first < 0 || count < 1 || first >= n)
    throw std::runtime_error("--index " + std::to_string(first) + " --count " + std::to_string(count) +
                             ": the plan has cases 0.." + std::to_string(n - 1));
  const int last = std::min(n, first + count);
  const std::string host = hostName();
  int status = 0;
  for (int i = first; i < last; ++i) {
    if (stop && stop()) {
      status = 1;
      break;
    }
    const Plan::PlanCase& c = plan.cases[i];
    if (skip_completed && completedFolder(dir, c.id)) continue;
    const std::string temp = caseTempDir(dir, c.id, host, ::getpid());
    std::error_code ec;
    fs::remove_all(temp, ec);
    fs::create_directories(temp, ec);
    if (ec) throw std::runtime_error("cannot create '" + temp + "': " + ec.message());
    const auto start = std::chrono::steady_clock::now();
    int rc = 0;
    {
      Redirect log((fs::path(temp) / kCaseLog).string());
      try {
        rc = run(plan.base, c.overrides, temp, c.render);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "cddr sweep: case %s: %s\n", c.id.c_str(), e.what());
        rc = 2;
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const CaseRecord rec = caseRecordFor(c.index, rc, temp, wall);
    writeFileAtomically((fs::path(temp) / kCaseFile).string(), caseRecordJson(rec));
    publishCase(temp, caseDir(dir, c.id));
    if (rc != 0) status = 1;
  }
  return status;
}

std::vector<int> casesToRun(const std::string& dir, const Plan& plan) {
  std::vector<int> todo;
  for (const Plan::PlanCase& c : plan.cases)
    if (!completedFolder(dir, c.id)) todo.push_back(c.index);
  return todo;
}

SweepTable collectTable(const std::string& dir, const std::function<void(SweepTable&)>& amend) {
  const Plan plan = loadPlan(dir);
  SweepTable t = buildTable(dir, plan);
  if (amend) amend(t);
  writeFileAtomically((fs::path(dir) / kSweepCsv).string(), sweepCsv(t));
  writeFileAtomically((fs::path(dir) / kSweepJson).string(), sweepJson(t));
  return t;
}

std::vector<int> selectForRendering(const Plan& plan, const SweepTable& t) {
  if (plan.render_mode != "best" && plan.render_mode != "worst") return {};
  const auto it = std::find(t.figures.begin(), t.figures.end(), plan.render_by);
  if (it == t.figures.end()) throw std::runtime_error("render.by: no summary figure `" + plan.render_by + "`");
  const std::size_t k = static_cast<std::size_t>(it - t.figures.begin());
  std::vector<const SweepTable::Row*> ranked;
  for (const auto& r : t.rows)
    if (r.status == "completed" && !std::isnan(r.figures[k])) ranked.push_back(&r);
  // best = the lowest values unless higher is better; worst the other end.
  const bool ascending = (plan.render_mode == "best") != plan.render_higher_is_better;
  std::stable_sort(ranked.begin(), ranked.end(), [&](const SweepTable::Row* a, const SweepTable::Row* b) {
    return ascending ? a->figures[k] < b->figures[k] : a->figures[k] > b->figures[k];
  });
  std::vector<int> out;
  for (std::size_t i = 0; i < ranked.size() && i < static_cast<std::size_t>(plan.render_count); ++i)
    out.push_back(ranked[i]->index);
  return out;
}

SweepStatus localStatus(const std::string& dir) {
  const Plan plan = loadPlan(dir);
  SweepStatus st;
  st.cases = static_cast<int>(plan.cases.size());
  for (const Plan::PlanCase& c : plan.cases) {
    std::optional<CaseRecord> rec;
    try {
      rec = loadCaseRecord(caseDir(dir, c.id));
    } catch (const std::exception&) {
    }
    if (rec) ++(rec->completed() ? st.completed : st.failed);
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(casesDir(dir), ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos &&
        name.find(".old") == std::string::npos)
      ++st.running;
  }
  st.missing = st.cases - st.completed - st.failed;
  return st;
}

}  // namespace cddr::sweep
