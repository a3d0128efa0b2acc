// `cddr sweep` with the local backend, through the program build/cddr: the
// table against each case's own summary and against a separate `cddr run`,
// failures recorded with their kind while the other cases complete,
// --resume, --jobs, and rejected sweeps that start nothing. The cases are
// 0.2 s on the reduced plant, so the whole file takes a few seconds.
#include "run_files.hpp"
#include "sweep_table.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace cddr::sweep {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

int runCommand(const std::string& cmd, std::string& output) {
  output.clear();
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int cddr(const std::string& args, std::string& output) { return runCommand(std::string(CDDR_BINARY) + " " + args, output); }

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// sweep.csv as rows of cells keyed by the header (no quoted cells in these tests).
std::vector<std::map<std::string, std::string>> readCsv(const fs::path& p) {
  std::istringstream in(readFile(p));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!l.empty() && l.back() == ',') cells.push_back("");
    return cells;
  };
  std::getline(in, line);
  header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

/// A figure of sweep.csv: empty is NaN (no value, e.g. the pre-flight's
/// first failure of a run whose pre-flight passed).
double cell(const std::string& text) { return text.empty() ? std::nan("") : std::stod(text); }

/// Equal, or both NaN.
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// Figures that measure the machine, not the run.
bool isWallTime(const std::string& key) { return key == "wall_time_s" || key == "realtime_factor"; }

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("cddr_test_sweep_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The paper's 3-cable case, 0.2 s on the reduced plant.
    std::ofstream(dir_ / "base.yaml") << "robot: {cables: 3, side: 1.0, mass: 1.0, pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}}\n"
                                         "trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0}\n"
                                         "controller: {kp: 2000, kd: 10}\n"
                                         "allocator: {method: exact, min_tension: 1.0}\n"
                                         "simulation: {model: reduced, duration: 0.2}\n"
                                         "output: {sample_hz: 1000}\n";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(SweepTest, TheTableHoldsEachCasesOwnSummaryAndEqualsASeparateRun) {
  const fs::path sweep = write("s.yaml", "base: base.yaml\naxes:\n  grid:\n    controller.kp: [1000, 4000]\n"
                                         "    controller.kd: [5, 20]\n");
  std::string out;
  ASSERT_EQ(cddr("sweep " + sweep.string() + " --out " + (dir_ / "out").string() + " --no-render --jobs 2", out), 0)
      << out;
  EXPECT_THAT(out, HasSubstr("4 cases: 4 completed, 0 failed"));
  const auto rows = readCsv(dir_ / "out" / kSweepCsv);
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("status"), "completed");
    const runfiles::Summary s = runfiles::loadSummary((dir_ / "out" / "cases" / row.at("id") / "summary.json").string());
    // Every figure of summaryNumbers() is a column, written to read back
    // exactly: equality, no tolerance.
    for (const auto& n : runfiles::summaryNumbers()) {
      ASSERT_TRUE(row.count(n.key)) << "sweep.csv has no column " << n.key;
      EXPECT_TRUE(same(cell(row.at(n.key)), n.value(s)))
          << "case " << row.at("id") << " " << n.key << ": sweep.csv " << row.at(n.key) << ", summary.json " << n.value(s);
    }
  }
  // Case 3 is kp = 4000, kd = 20: the same as a separate `cddr run` of
  // those overrides, apart from the wall time.
  EXPECT_EQ(rows[3].at("controller.kp"), "4000");
  EXPECT_EQ(rows[3].at("controller.kd"), "20");
  ASSERT_EQ(cddr("run " + (dir_ / "base.yaml").string() + " --set controller.kp=4000 --set controller.kd=20 --out " +
                     (dir_ / "single").string() + " --no-render -q",
                 out),
            0)
      << out;
  const runfiles::Summary single = runfiles::loadSummary((dir_ / "single" / "summary.json").string());
  for (const auto& n : runfiles::summaryNumbers()) {
    if (isWallTime(n.key)) continue;
    EXPECT_TRUE(same(cell(rows[3].at(n.key)), n.value(single)))
        << n.key << ": sweep.csv " << rows[3].at(n.key) << ", cddr run " << n.value(single);
  }
  // The case folder is a full run folder, with its record.
  const auto rec = loadCaseRecord((dir_ / "out" / "cases" / "0003").string());
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->exit_status, 0);
  EXPECT_EQ(rec->index, 3);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "cases" / "0003" / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "cases" / "0003" / "scenario.yaml"));
  // No temporary folder is left.
  for (const auto& e : fs::directory_iterator(dir_ / "out" / "cases"))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST_F(SweepTest, AFailedCaseIsRecordedWithItsKindTheOthersCompleteAndResumeRerunsOnlyIt) {
  // max_tension 1.2 N with min 1 N: the allocation is infeasible from the
  // start, so that case stops part-way (allocator_infeasible, exit 1).
  const fs::path sweep = write("s.yaml", "base: base.yaml\naxes:\n  grid:\n    allocator.max_tension: [.inf, 1.2, 1000]\n");
  const fs::path out = dir_ / "out";
  std::string text;
  EXPECT_EQ(cddr("sweep " + sweep.string() + " --out " + out.string() + " --no-render -q", text), 1) << text;
  auto rows = readCsv(out / kSweepCsv);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("status"), "completed");
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_EQ(rows[1].at("failure_kind"), "allocator_infeasible");
  EXPECT_EQ(rows[2].at("status"), "completed");
  EXPECT_THAT(text, HasSubstr("1 failed (allocator_infeasible 1)"));

  // --resume: case 1 (failed) and case 2 (its folder removed) run again,
  // case 0 does not: its case.json keeps its modification time.
  const auto before0 = fs::last_write_time(out / "cases" / "0000" / kCaseFile);
  const auto before1 = fs::last_write_time(out / "cases" / "0001" / kCaseFile);
  fs::remove_all(out / "cases" / "0002");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // past the file system's time resolution
  EXPECT_EQ(cddr("sweep " + sweep.string() + " --out " + out.string() + " --no-render --resume", text), 1) << text;
  EXPECT_THAT(text, HasSubstr("--resume: 2 of 3 cases to run"));
  EXPECT_EQ(fs::last_write_time(out / "cases" / "0000" / kCaseFile), before0);
  EXPECT_GT(fs::last_write_time(out / "cases" / "0001" / kCaseFile), before1);
  rows = readCsv(out / kSweepCsv);
  EXPECT_EQ(rows[2].at("status"), "completed");
  EXPECT_EQ(rows[1].at("failure_kind"), "allocator_infeasible");

  // A changed sweep file does not resume into the old folder.
  const fs::path changed = write("s.yaml", "base: base.yaml\naxes:\n  grid:\n    allocator.max_tension: [.inf, 1000]\n");
  EXPECT_EQ(cddr("sweep " + changed.string() + " --out " + out.string() + " --no-render --resume", text), 2);
  EXPECT_THAT(text, HasSubstr("differ from those of"));
}

TEST_F(SweepTest, ACaseOverItsTimeoutIsKilledAndRecordedTheOthersComplete) {
  // 3600 s of the Simbody plant takes far longer than 1.5 s of wall time on
  // any machine: even at 1000x real time it would take 3.6 s (60 s of this
  // continuous-control case took only 0.8 s on the fast Simbody of
  // tools/fast_simbody.sh, so 60 s no longer timed out); 0.2 s of the
  // reduced plant takes milliseconds.
  const fs::path sweep = write("s.yaml", "base: base.yaml\naxes:\n  zip:\n    simulation.duration: [0.2, 3600]\n"
                                         "    simulation.model: [reduced, simbody]\n");
  const fs::path out = dir_ / "out";
  std::string text;
  EXPECT_EQ(cddr("sweep " + sweep.string() + " --out " + out.string() + " --no-render -q --case-timeout 1.5", text), 1)
      << text;
  const auto rows = readCsv(out / kSweepCsv);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "completed");
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_EQ(rows[1].at("failure_kind"), "timeout");
  const auto rec = loadCaseRecord((out / "cases" / "0001").string());
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->exit_status, -1);
  EXPECT_GE(rec->wall_time_s, 1.5);
}

TEST_F(SweepTest, SigintStopsTheSweepAndMarksTheRunningCasesInterrupted) {
  // Two slow cases on two workers and a third waiting: SIGINT to the pool
  // once both have started. The third never starts (missing), the two
  // running end their runs and record them as interrupted.
  const fs::path sweep = write("s.yaml", "base: base.yaml\nset: {simulation.model: simbody, simulation.duration: 60}\n"
                                         "axes:\n  grid:\n    controller.kp: [1000, 2000, 3000]\n");
  const fs::path out = dir_ / "out";
  const std::string log = (dir_ / "sweep.log").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    const std::string file = sweep.string(), o = out.string();
    ::execl(CDDR_BINARY, CDDR_BINARY, "sweep", file.c_str(), "--out", o.c_str(), "--no-render", "--jobs", "2",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until both workers have written into their temporary folders.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  auto started = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / "cases", ec))
      n += e.path().filename().string().find(".tmp.") != std::string::npos && fs::exists(e.path() / "timeseries.csv.part", ec);
    return n;
  };
  while (started() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(started(), 2) << readFile(log);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << readFile(log);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  const auto rows = readCsv(out / kSweepCsv);
  ASSERT_EQ(rows.size(), 3u) << readFile(log);
  for (int i : {0, 1}) {
    EXPECT_EQ(rows[i].at("status"), "failed") << readFile(log);
    EXPECT_EQ(rows[i].at("failure_kind"), "interrupted") << readFile(log);
  }
  EXPECT_EQ(rows[2].at("status"), "missing");
  EXPECT_THAT(readFile(log), HasSubstr("rerun with --resume"));
}

TEST_F(SweepTest, TwoJobsGiveTheSameFiguresAsOne) {
  const fs::path sweep = write("s.yaml", "base: base.yaml\naxes:\n  random:\n    samples: 4\n    seed: 5\n"
                                         "    robot.mass: {relative: 20}\n    robot.pulley.inertia: {relative: 20}\n");
  std::string text;
  ASSERT_EQ(cddr("sweep " + sweep.string() + " --out " + (dir_ / "one").string() + " --no-render -q --jobs 1", text), 0)
      << text;
  ASSERT_EQ(cddr("sweep " + sweep.string() + " --out " + (dir_ / "two").string() + " --no-render -q --jobs 2", text), 0)
      << text;
  const auto one = readCsv(dir_ / "one" / kSweepCsv), two = readCsv(dir_ / "two" / kSweepCsv);
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(two.size(), 4u);
  for (std::size_t i = 0; i < one.size(); ++i)
    for (const auto& [key, value] : one[i]) {
      if (isWallTime(key)) continue;
      EXPECT_EQ(value, two[i].at(key)) << "case " << i << " " << key;
    }
}

TEST_F(SweepTest, ARejectedCaseStartsNothing) {
  const fs::path sweep = write("s.yaml", "base: base.yaml\naxes:\n  grid:\n    controller.kp: [1000, -1]\n");
  std::string text;
  EXPECT_EQ(cddr("sweep " + sweep.string() + " --out " + (dir_ / "out").string(), text), 2);
  EXPECT_THAT(text, HasSubstr("case 1 (controller.kp=-1): --set controller.kp=-1: controller.kp:"));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "a rejected sweep wrote its folder";
}

TEST_F(SweepTest, StatusCountsTheCasesAndOptionsOfTheOtherBackendAreRejected) {
  const fs::path sweep = write("s.yaml", "base: base.yaml\naxes:\n  grid:\n    allocator.max_tension: [.inf, 1.2]\n");
  std::string text;
  cddr("sweep " + sweep.string() + " --out " + (dir_ / "out").string() + " --no-render -q", text);
  EXPECT_EQ(cddr("sweep status " + (dir_ / "out").string(), text), 0) << text;
  EXPECT_THAT(text, HasSubstr("2 cases: 1 completed, 1 failed, 0 running, 0 not run"));
  // A local sweep has no Slurm job to ask about.
  EXPECT_EQ(cddr("sweep status " + (dir_ / "out").string() + " --backend slurm", text), 2);
  EXPECT_THAT(text, HasSubstr("no Slurm job recorded"));
  // Options of one backend given to the other: an error, nothing run.
  EXPECT_EQ(cddr("sweep " + sweep.string() + " --out " + (dir_ / "o2").string() + " --chunk 2", text), 2);
  EXPECT_THAT(text, HasSubstr("--chunk does not apply to --backend local"));
  EXPECT_EQ(cddr("sweep " + sweep.string() + " --out " + (dir_ / "o3").string() + " --backend slurm --case-timeout 5",
                 text),
            2);
  EXPECT_THAT(text, HasSubstr("--case-timeout does not apply to --backend slurm (give Slurm a time limit"));
  EXPECT_FALSE(fs::exists(dir_ / "o2"));
  EXPECT_FALSE(fs::exists(dir_ / "o3"));
}

}  // namespace
}  // namespace cddr::sweep
