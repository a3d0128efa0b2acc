// The Slurm backend of `cddr sweep` (scenarios/runner/sweep_slurm.hpp)
// against a real one-node Slurm cluster that the ctest fixture starts
// (tools/slurm_cluster.sh; tests/slurm/CMakeLists.txt). Each array task runs
// tests/slurm/stand_in_task.sh instead of `cddr sweep run-case`, so the
// tests see Slurm's states for tasks that succeed, fail with an exit code,
// are cancelled and run out of time, whatever the sweep code does.
#include "sweep_slurm.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;
using namespace cddr::runner;

namespace {

// The cluster is set up by the fixture; without Slurm's commands (the
// packages could not be installed, and the fixture's start was skipped:
// tools/slurm_cluster.sh checks the same commands) there is nothing to test
// against.
#define REQUIRE_SLURM()                                                                     \
  do {                                                                                      \
    if (std::system("for c in munged slurmctld slurmd sbatch scontrol; do "                 \
                    "command -v $c || exit 1; done >/dev/null 2>&1") != 0)                  \
      GTEST_SKIP() << "Slurm is not installed (Debian packages slurmctld slurmd munge "     \
                      "slurm-client, tools/deps.sh): the Slurm backend is not tested";      \
    setenv("SLURM_CONF", CDDR_TEST_SLURM_CONF, 1);                                          \
  } while (0)

std::string readFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A fresh folder per test under the build tree (visible to the node: the
/// same machine).
fs::path freshDir(const std::string& name) {
  const fs::path d = fs::absolute(fs::path("slurm_tests") / name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> standIn(const fs::path& out, int failIndex, int sleepIndex) {
  const char* src = std::getenv("CDDR_SOURCE_DIR");
  return {(fs::path(src ? src : ".") / "tests/slurm/stand_in_task.sh").string(), out.string(),
          std::to_string(failIndex), std::to_string(sleepIndex)};
}

std::string describe(const std::vector<TaskStatus>& states) {
  std::ostringstream s;
  for (const auto& t : states)
    s << " task " << t.task << ": " << taskStateName(t.state) << " (" << t.slurm_state
      << ", exit " << t.exit_code << ":" << t.signal << ")";
  return s.str();
}

/// Polls until `task` is running and its stand-in has written `record`
/// (so it is in its sleep); a bound of 60 s, far beyond the scheduler's
/// seconds on an idle node.
void waitUntilRunning(const fs::path& dir, int task, const fs::path& record) {
  for (int i = 0; i < 300; ++i) {
    const auto states = slurmTaskStates(dir);
    if (states.at(task).state == TaskState::Running && !readFile(record).empty()) return;
    ASSERT_FALSE(finished(states.at(task).state)) << "task " << task << " ended before it was seen running:" << describe(states);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  FAIL() << "task " << task << " did not start within 60 s";
}

}  // namespace

TEST(SlurmScript, ArrayOverChunksWithTheLastOneShorter) {
  // 7 cases in chunks of 3: tasks 0..2, the last with one case; at most 2
  // at once (%2); the options' setup lines come before the command.
  const fs::path dir = freshDir("script");
  SlurmOptions o;
  o.chunk = 3;
  o.max_parallel = 2;
  o.setup_lines = {"module load gcc/12"};
  const fs::path script = writeSlurmScript(dir, 7, o, {"/opt/cddr bin/cddr", "sweep", "run-case", "/d"});
  EXPECT_EQ(script, dir / "slurm" / "sweep.sbatch");
  const std::string text = readFile(script);
  for (const std::string& expected : std::vector<std::string>{"#!/bin/bash\n", "#SBATCH --array=0-2%2\n",
        "#SBATCH --output=" + (dir / "slurm" / "task_%A_%a.out").string() + "\n",
        "module load gcc/12\n", "cases=7\n", "chunk=3\n",
        "exec '/opt/cddr bin/cddr' sweep run-case /d --index \"$first\" --count \"$count\"\n"})
    EXPECT_NE(text.find(expected), std::string::npos) << "expected in the script: " << expected << "\nscript:\n" << text;
  // The script's own arithmetic for each task's first case and count.
  for (const auto& [task, expected] : std::vector<std::pair<int, std::string>>{{0, "0 3"}, {1, "3 3"}, {2, "6 1"}}) {
    const std::string cmd = "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash -c '" +
                            "eval \"$(grep -E \"^(cases|chunk|first|count)=\" " + script.string() +
                            ")\"; echo \"$first $count\"' > " + (dir / "out").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_EQ(readFile(dir / "out"), expected + "\n") << "task " << task;
  }
}

TEST(SlurmScript, AnExplicitTaskListIsTheArrayAndOutsideTasksAreRejected) {
  // A resumed sweep submits only its unfinished chunks: tasks 1 and 3 of 4.
  const fs::path dir = freshDir("list");
  SlurmOptions o;
  o.chunk = 2;
  o.max_parallel = 1;
  o.tasks = {1, 3};
  const std::string text = readFile(writeSlurmScript(dir, 7, o, {"true"}));
  EXPECT_NE(text.find("#SBATCH --array=1,3%1\n"), std::string::npos) << text;
  o.tasks = {4};  // 7 cases in chunks of 2 are tasks 0..3
  try {
    writeSlurmScript(dir, 7, o, {"true"});
    FAIL() << "task 4 of 4 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("array task 4 is outside 0..3"), std::string::npos) << e.what();
  }
}

TEST(SlurmScript, CasesOfFailedTasksWithoutAFolderTakeSlurmsKind) {
  // 6 cases in chunks of 2: task 0 completed; task 1 was cancelled after
  // its case 2 failed on its own (allocator_infeasible) and before case 3
  // started; task 2 ran out of time in case 4 (Slurm's SIGTERM reached the
  // run, which recorded itself interrupted) before case 5 started. Only the
  // cases with no record take their task's kind.
  cddr::sweep::SweepTable t;
  t.figures = {"peak_error_m"};
  const struct { const char* status; const char* kind; } rows[] = {
      {"completed", ""}, {"completed", ""}, {"failed", "allocator_infeasible"},
      {"missing", ""},   {"failed", "interrupted"}, {"missing", ""}};
  for (int i = 0; i < 6; ++i) {
    cddr::sweep::SweepTable::Row r;
    r.index = i;
    r.status = rows[i].status;
    r.failure_kind = rows[i].kind;
    t.rows.push_back(r);
  }
  t.completed = 2;
  t.failed = 2;
  t.missing = 2;
  std::vector<TaskStatus> states(3);
  states[0] = {0, TaskState::Completed, "COMPLETED", 0, 0};
  states[1] = {1, TaskState::Cancelled, "CANCELLED", 0, 15};
  states[2] = {2, TaskState::TimedOut, "TIMEOUT", 0, 15};
  EXPECT_EQ(markFailedTasks(t, states, 2), 2);
  const char* expected[][2] = {{"completed", ""}, {"completed", ""}, {"failed", "allocator_infeasible"},
                               {"failed", "cancelled"}, {"failed", "interrupted"}, {"failed", "timeout"}};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(t.rows[i].status, expected[i][0]) << "case " << i;
    EXPECT_EQ(t.rows[i].failure_kind, expected[i][1]) << "case " << i;
  }
  EXPECT_EQ(t.failed, 4);
  EXPECT_EQ(t.missing, 0);
  // Pending, running and completed tasks are no failure: their missing
  // cases stay missing.
  for (TaskState s : {TaskState::Pending, TaskState::Running, TaskState::Completed, TaskState::Unknown})
    EXPECT_EQ(slurmFailureKind(s), "") << taskStateName(s);
}

TEST(SlurmScript, RunCaseCommandNamesThisProgramAndTheFolderAbsolutely) {
  // A task starts on another node in another folder: both paths absolute.
  const auto cmd = runCaseCommand("some/sweep");
  ASSERT_EQ(cmd.size(), 4u);
  EXPECT_EQ(cmd[0], fs::canonical("/proc/self/exe").string());
  EXPECT_EQ(cmd[1] + " " + cmd[2], "sweep run-case");
  EXPECT_EQ(cmd[3], (fs::current_path() / "some/sweep").string());
}

TEST(SlurmScript, RejectsBadCountsNamingTheOption) {
  const fs::path dir = freshDir("bad");
  SlurmOptions o;
  o.chunk = 0;
  try {
    writeSlurmScript(dir, 4, o, {"true"});
    FAIL() << "chunk 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--chunk must be >= 1, got 0"), std::string::npos) << e.what();
  }
  o.chunk = 1;
  o.max_parallel = -1;
  EXPECT_THROW(writeSlurmScript(dir, 4, o, {"true"}), std::invalid_argument);
  o.max_parallel = 0;
  EXPECT_THROW(writeSlurmScript(dir, 0, o, {"true"}), std::invalid_argument);
}

TEST(SlurmScript, MissingSbatchIsNamed) {
  const fs::path dir = freshDir("nosbatch");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent", 1);
  try {
    submitSlurmArray(dir, 1, SlurmOptions{}, {"true"});
    setenv("PATH", path.c_str(), 1);
    FAIL() << "submitted without sbatch";
  } catch (const SlurmError& e) {
    setenv("PATH", path.c_str(), 1);
    EXPECT_NE(std::string(e.what()).find("`sbatch --parsable"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not on PATH"), std::string::npos) << e.what();
  }
}

TEST(SlurmCluster, CompletedFailedAndCancelledTasksAsSlurmReportsThem) {
  REQUIRE_SLURM();
  // 7 cases in chunks of 2: tasks 0..3 run cases (0,2) (2,2) (4,2) (6,1).
  // Task 2 (first case 4) exits 3; task 3 (case 6) sleeps and is cancelled.
  // At most 3 at once: the pending remainder's record reads "2-3%3".
  const fs::path dir = freshDir("states");
  SlurmOptions o;
  o.chunk = 2;
  o.max_parallel = 3;
  const std::string job = submitSlurmArray(dir, 7, o, standIn(dir, 4, 6));
  EXPECT_EQ(readFile(dir / "slurm" / "job_id"), job + "\n");
  waitUntilRunning(dir, 3, dir / "ran_6");
  ASSERT_EQ(std::system(("scancel " + job + "_3").c_str()), 0);
  const auto states = waitForSlurmArray(dir, std::chrono::milliseconds(200));
  ASSERT_EQ(states.size(), 4u);
  const struct { TaskState state; int exit_code; } expected[] = {
      {TaskState::Completed, 0}, {TaskState::Completed, 0}, {TaskState::Failed, 3}, {TaskState::Cancelled, 0}};
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(states[t].state, expected[t].state) << "task " << t << ", expected "
        << taskStateName(expected[t].state) << ", found:" << describe(states);
    EXPECT_EQ(states[t].exit_code, expected[t].exit_code) << "task " << t << describe(states);
  }
  EXPECT_EQ(states[2].slurm_state, "FAILED");
  EXPECT_EQ(states[3].slurm_state, "CANCELLED");
  EXPECT_NE(states[3].signal, 0) << "a cancelled task ends by a signal:" << describe(states);
  // Each task ran its own chunk (the stand-in's record "index count task").
  for (const auto& [index, record] : std::vector<std::pair<int, std::string>>{
           {0, "0 2 0"}, {2, "2 2 1"}, {4, "4 2 2"}, {6, "6 1 3"}})
    EXPECT_EQ(readFile(dir / ("ran_" + std::to_string(index))), record + "\n") << "case " << index;
  EXPECT_TRUE(fs::exists(dir / "slurm" / ("task_" + job + "_2.out")));
}

TEST(SlurmCluster, TaskOverItsTimeLimitIsTimedOut) {
  REQUIRE_SLURM();
  // Slurm's time limits are whole minutes and its controller checks them
  // every 30 s: this test waits 60..95 s for the one-minute limit.
  const fs::path dir = freshDir("timeout");
  SlurmOptions o;
  o.sbatch_options = "--time=1";
  submitSlurmArray(dir, 1, o, standIn(dir, -1, 0));
  const auto states = waitForSlurmArray(dir, std::chrono::seconds(1));
  ASSERT_EQ(states.size(), 1u);
  EXPECT_EQ(states[0].state, TaskState::TimedOut) << "found:" << describe(states);
  EXPECT_EQ(states[0].slurm_state, "TIMEOUT");
}

TEST(SlurmCluster, RefusedOptionsQuoteSbatch) {
  REQUIRE_SLURM();
  const fs::path dir = freshDir("refused");
  SlurmOptions o;
  o.sbatch_options = "--partition=no_such_partition";
  try {
    submitSlurmArray(dir, 2, o, {"true"});
    FAIL() << "sbatch accepted a partition that does not exist";
  } catch (const SlurmError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("`sbatch --parsable --partition=no_such_partition "), std::string::npos) << m;
    EXPECT_NE(m.find("refused the job array"), std::string::npos) << m;
    EXPECT_NE(m.find("invalid partition"), std::string::npos) << "sbatch's stderr quoted: " << m;
  }
  EXPECT_FALSE(fs::exists(dir / "slurm" / "job_id"));
}

TEST(SlurmCluster, UnreachableControllerIsAClearError) {
  REQUIRE_SLURM();
  // The cluster's own configuration with a controller port nothing listens
  // on (port 1 needs root to bind and is not Slurm's), and a one-second
  // message timeout so that each poll fails at once.
  const fs::path dir = freshDir("unreachable");
  std::string conf = readFile(std::getenv("SLURM_CONF"));
  const auto at = conf.find("SlurmctldPort=");
  ASSERT_NE(at, std::string::npos);
  conf.replace(at, conf.find('\n', at) - at, "SlurmctldPort=1");
  std::ofstream(dir / "dead.conf") << conf << "MessageTimeout=1\n";
  fs::create_directories(dir / "slurm");
  std::ofstream(dir / "slurm" / "job.json") << R"({"job_id": "1", "tasks": 1, "cases": 1, "chunk": 1})";
  setenv("SLURM_CONF", (dir / "dead.conf").c_str(), 1);
  try {
    waitForSlurmArray(dir, std::chrono::milliseconds(100));
    FAIL() << "waited on an unreachable controller without an error";
  } catch (const SlurmError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Slurm unreachable for 3 polls"), std::string::npos) << m;
    EXPECT_NE(m.find("`scontrol show job"), std::string::npos) << m;
    EXPECT_NE(m.find("Unable to contact slurm controller"), std::string::npos) << m;
  }
}
