// `cddr sweep --backend slurm` through the program, against the real
// one-node Slurm cluster that the ctest fixture starts (tests/slurm/): the
// same sweep through the local pool and through Slurm gives the same table;
// a task cancelled with scancel is reported cancelled by status and collect;
// --resume submits only the unfinished tasks.
#include "sweep_slurm.hpp"
#include "sweep_table.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;
using namespace cddr::runner;
using cddr::sweep::SweepTable;

namespace {

bool slurmInstalled() {
  return std::system("for c in munged slurmctld slurmd sbatch scontrol scancel; do "
                     "command -v $c || exit 1; done >/dev/null 2>&1") == 0;
}

#define REQUIRE_SLURM_CLI()                                                                 \
  do {                                                                                      \
    if (!slurmInstalled())                                                                  \
      GTEST_SKIP() << "Slurm is not installed (tools/deps.sh): the Slurm backend is not tested"; \
    setenv("SLURM_CONF", CDDR_TEST_SLURM_CONF, 1); /* the fixture's cluster, for cddr and sbatch */ \
  } while (0)

/// Runs a shell command line; its exit status and its stdout and stderr.
int shell(const std::string& line, std::string& output) {
  output.clear();
  FILE* p = ::popen((line + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) output += buf.data();
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}
int cddr(const std::string& args, std::string& output) { return shell(std::string(CDDR_BINARY) + " " + args, output); }

std::string readFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The columns that differ between two runs of the same case by design:
/// the wall-clock figures of summary.json (wall_time_s, realtime_factor:
/// how fast this machine was at that moment) and the case record's
/// case_wall_time_s and host (where and how long the worker ran).
bool isWallTime(const std::string& figure) { return figure == "wall_time_s" || figure == "realtime_factor"; }

/// Equal as doubles, NaN (a figure a case does not have) equal to NaN.
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// DIR/sweep.json through the sweep table's own reader, after checking
/// that DIR/sweep.csv is that table (sweepCsv of it, byte for byte), so
/// comparing the parsed tables compares sweep.csv too.
SweepTable loadTable(const fs::path& dir) {
  const SweepTable t = cddr::sweep::loadSweepJson((dir / cddr::sweep::kSweepJson).string());
  EXPECT_EQ(cddr::sweep::sweepCsv(t), readFile(dir / cddr::sweep::kSweepCsv))
      << dir << ": sweep.csv is not the table of sweep.json";
  return t;
}

/// Every row and figure of `found` equals `expected`, apart from the wall
/// times (isWallTime). Exact equality: both backends run the same program
/// on the same machine, with the same inputs.
void expectSameTable(const SweepTable& expected, const SweepTable& found, const std::string& what) {
  ASSERT_EQ(found.figures, expected.figures) << what;
  ASSERT_EQ(found.rows.size(), expected.rows.size()) << what;
  for (std::size_t i = 0; i < expected.rows.size(); ++i) {
    const auto &e = expected.rows[i], &f = found.rows[i];
    EXPECT_EQ(f.index, e.index) << what;
    EXPECT_EQ(f.status, e.status) << what << " case " << i;
    EXPECT_EQ(f.failure_kind, e.failure_kind) << what << " case " << i;
    EXPECT_EQ(f.exit_status, e.exit_status) << what << " case " << i;
    EXPECT_EQ(f.values, e.values) << what << " case " << i;
    for (std::size_t k = 0; k < expected.figures.size(); ++k) {
      if (isWallTime(expected.figures[k])) continue;
      EXPECT_TRUE(same(f.figures[k], e.figures[k]))
          << what << " case " << i << " " << expected.figures[k] << ": expected (local) " << e.figures[k]
          << ", found " << f.figures[k] << ", tolerance 0";
    }
  }
  EXPECT_EQ(found.completed, expected.completed) << what;
  EXPECT_EQ(found.failed, expected.failed) << what;
}

class SweepBackends : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Under the build tree: the node (this machine) sees it, as a cluster's
    // nodes see a shared file system.
    dir_ = fs::absolute(fs::path("slurm_tests") / ("backends_" + std::string(info->name())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  /// A sweep of the paper's 3-cable case (Fig. 9), with `axes` as the sweep
  /// file's axes block and `set` fixed (by default 0.2 s each on the
  /// reduced plant with the exact allocator: milliseconds a case).
  fs::path sweepFile(const std::string& axes,
                     const std::string& set = "simulation.duration: 0.2, simulation.model: reduced, "
                                              "allocator.method: exact") {
    const char* src = std::getenv("CDDR_SOURCE_DIR");
    const fs::path base = fs::path(src ? src : ".") / "scenarios/paper/three_cable_feedforward.yaml";
    return write("s.yaml", "base: " + base.string() +
                               "\nset: {" + set + "}\n"
                               "axes:\n" + axes);
  }
  fs::path dir_;
};

TEST_F(SweepBackends, TheSameSweepGivesTheSameTableLocallyAndOnSlurm) {
  REQUIRE_SLURM_CLI();
  // 8 cases: kp from 1000 to 4500; case 6 has max_tension 1.2 N with the
  // minimum at 1 N, so its allocation is infeasible at once and it fails
  // part-way (allocator_infeasible, exit 1), in both backends.
  const fs::path s = sweepFile("  zip:\n    controller.kp: [1000, 1500, 2000, 2500, 3000, 3500, 4000, 4500]\n"
                               "    allocator.max_tension: [.inf, .inf, .inf, .inf, .inf, .inf, 1.2, .inf]\n");
  std::string out;
  ASSERT_EQ(cddr("sweep " + s.string() + " --out " + (dir_ / "local").string() + " --no-render -q --jobs 2", out), 1)
      << out;
  const SweepTable local = loadTable(dir_ / "local");
  ASSERT_EQ(local.rows.size(), 8u);
  ASSERT_EQ(local.rows[6].status, "failed") << out;
  EXPECT_EQ(local.rows[6].failure_kind, "allocator_infeasible");
  EXPECT_EQ(local.completed, 7);

  for (const int chunk : {1, 3}) {
    const fs::path dir = dir_ / ("slurm_chunk" + std::to_string(chunk));
    const std::string what = "--backend slurm --chunk " + std::to_string(chunk);
    EXPECT_EQ(cddr("sweep " + s.string() + " --out " + dir.string() + " --no-render --backend slurm --wait --poll 0.2"
                       " --chunk " + std::to_string(chunk),
                   out),
              1)
        << what << ": one case failed\n" << out;
    EXPECT_NE(out.find("submitted Slurm job array"), std::string::npos) << out;
    EXPECT_NE(out.find("8 cases: 7 completed, 1 failed (allocator_infeasible 1), 0 missing"), std::string::npos)
        << out;
    const SlurmJob job = loadSlurmJob(dir);
    EXPECT_EQ(job.chunk, chunk);
    EXPECT_EQ(job.tasks, (8 + chunk - 1) / chunk) << what;
    expectSameTable(local, loadTable(dir), what);
    // Slurm's own word on the task of the failed case: run-case exits 1.
    const auto states = slurmTaskStates(dir);
    EXPECT_EQ(states.at(6 / chunk).state, TaskState::Failed) << what;
    EXPECT_EQ(states.at(6 / chunk).exit_code, 1) << what;
  }

  // --resume of the chunked sweep: only task 2 (cases 6 and 7) is
  // submitted, as an explicit --array list; case 6 runs (and fails) again,
  // case 7 (completed) is skipped: its case.json keeps its time.
  const fs::path dir = dir_ / "slurm_chunk3";
  const auto before6 = fs::last_write_time(dir / "cases" / "0006" / cddr::sweep::kCaseFile);
  const auto before7 = fs::last_write_time(dir / "cases" / "0007" / cddr::sweep::kCaseFile);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // past the file system's time resolution
  EXPECT_EQ(cddr("sweep " + s.string() + " --out " + dir.string() +
                     " --no-render --backend slurm --chunk 3 --resume --wait --poll 0.2",
                 out),
            1)
      << out;
  EXPECT_NE(out.find("1 task for 1 case (chunk 3)"), std::string::npos) << out;
  EXPECT_NE(readFile(dir / "slurm" / "sweep.sbatch").find("#SBATCH --array=2\n"), std::string::npos);
  EXPECT_GT(fs::last_write_time(dir / "cases" / "0006" / cddr::sweep::kCaseFile), before6);
  EXPECT_EQ(fs::last_write_time(dir / "cases" / "0007" / cddr::sweep::kCaseFile), before7);
  expectSameTable(local, loadTable(dir), "--resume");
}

TEST_F(SweepBackends, ACancelledTaskIsReportedCancelledByStatusAndCollect) {
  REQUIRE_SLURM_CLI();
  // 4 cases in chunks of 3: task 0 runs cases 0..2, task 1 case 3. Case 0
  // is 30 s of the Simbody plant (many seconds of wall time), so task 0 is
  // cancelled while it runs it: Slurm's SIGTERM ends that run, which records
  // itself interrupted (its own case.json), and cases 1 and 2 never start:
  // Slurm's CANCELLED is all they have. (A task cancelled while still
  // pending leaves no record at all on a cluster without accounting, as
  // this one: its cases stay "missing", and Slurm's state "unknown".)
  const fs::path s = sweepFile("  zip:\n    controller.kp: [2000, 2500, 3000, 3500]\n"
                               "    simulation.model: [simbody, reduced, reduced, reduced]\n"
                               "    simulation.duration: [30, 0.2, 0.2, 0.2]\n",
                               "allocator.method: exact");
  const fs::path dir = dir_ / "out";
  std::string out;
  ASSERT_EQ(cddr("sweep " + s.string() + " --out " + dir.string() + " --no-render --backend slurm --chunk 3", out), 0)
      << out;
  EXPECT_NE(out.find("2 tasks for 4 cases (chunk 3)"), std::string::npos) << out;
  const SlurmJob job = loadSlurmJob(dir);
  // Until case 0's temporary folder exists: the task runs cddr, whose stop
  // handlers are installed. 60 s: far beyond an idle node's scheduling delay.
  bool started = false;
  for (int i = 0; i < 300 && !started; ++i) {
    for (const auto& e : fs::directory_iterator(dir / "cases"))
      started = started || e.path().filename().string().rfind(".0000.tmp.", 0) == 0;
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(started) << "case 0 did not start within 60 s";
  ASSERT_EQ(std::system(("scancel " + job.job_id + "_0").c_str()), 0);
  waitForSlurmArray(dir, std::chrono::milliseconds(200));

  ASSERT_EQ(cddr("sweep status " + dir.string(), out), 0) << out;
  EXPECT_NE(out.find("4 cases: 1 completed, 1 failed, 0 running, 2 not run"), std::string::npos) << out;
  EXPECT_NE(out.find("Slurm job " + job.job_id + ": 2 tasks (chunk 3): cancelled 1, completed 1\n"
                     "  their cases by task state: cancelled 3, completed 1"),
            std::string::npos)
      << out;
  // Slurm says task 0 was cancelled: its cases without a folder are failed
  // with that kind, not missing; case 0 keeps its own record's kind.
  EXPECT_EQ(cddr("sweep collect " + dir.string() + " --no-render", out), 0) << out;
  EXPECT_NE(out.find("4 cases: 1 completed, 3 failed (cancelled 2, interrupted 1), 0 missing"), std::string::npos)
      << out;
  const SweepTable t = loadTable(dir);
  const char* kinds[] = {"interrupted", "cancelled", "cancelled", ""};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(t.rows.at(i).failure_kind, kinds[i]) << "case " << i;
  EXPECT_EQ(t.rows.at(3).status, "completed");
  EXPECT_FALSE(fs::exists(dir / "cases" / "0001"));

  // Slurm unreachable: status says so (the case folders' counts first).
  std::string conf = readFile(std::getenv("SLURM_CONF"));
  const auto at = conf.find("SlurmctldPort=");
  ASSERT_NE(at, std::string::npos);
  conf.replace(at, conf.find('\n', at) - at, "SlurmctldPort=1");  // nothing listens there
  std::ofstream(dir_ / "dead.conf") << conf << "MessageTimeout=1\n";
  EXPECT_EQ(shell("SLURM_CONF=" + (dir_ / "dead.conf").string() + " " + CDDR_BINARY + " sweep status " + dir.string(),
                  out),
            2)
      << out;
  EXPECT_NE(out.find("4 cases: 1 completed, 1 failed"), std::string::npos) << out;
  EXPECT_NE(out.find("cddr sweep status: Slurm: `scontrol show job"), std::string::npos) << out;
}

}  // namespace
