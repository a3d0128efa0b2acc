// Inputs and situations at the edges, as a careful new user meets them:
// one section per finding of the list below, in its order, each test run
// against the program build/cddr (or the library under it).
//   1. output folders keep the user's files
//   2. one writer per folder
//   3. honest completion
//   4. --resume sees an edited base file
//   5. signals act at once
//   6. the figures of a failed run
//   7. input words are not changed
//   8. checks that cannot be bypassed
//   9. rules the loader owns
//  10. messages keep their format
//  11. failures carry their name
//  12. bounded reads
//  13. a pre-flight that sees fast features
//  14. small ones
//
// Longer than 600 lines: the file reads as the list above, one section per
// finding with the tests and helpers of that finding beside it; split, the
// list would be read across files.
#include "path_files.hpp"
#include "scenario.hpp"
#include "sweep_file.hpp"
#include "run.hpp"
#include "run_files.hpp"
#include "sweep_table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace cddr {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// A new, absent folder under the system's temporary folder.
fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cddr_test_edges_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

/// Quotes one shell word.
std::string sh(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs build/cddr with `args` (shell words) from `cwd` (none: here); its
/// exit status, its stdout and stderr together in `output`.
int runCli(const std::string& args, std::string& output, const fs::path& cwd = {}) {
  const std::string cmd =
      (cwd.empty() ? std::string() : "cd " + sh(cwd.string()) + " && ") + CDDR_BINARY + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  output.clear();
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Starts build/cddr with `args` (no shell), stdout and stderr to `log`.
pid_t spawnCli(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f) ::dup2(::fileno(stdout), 2);
    std::vector<char*> argv{const_cast<char*>(CDDR_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(CDDR_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits up to `seconds` for pid; its exit status, or -1 (killed, timed out).
int waitCli(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

int csvRows(const fs::path& file) {
  std::ifstream csv(file);
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  return rows;
}

/// Every regular file under `dir` with its bytes, by path relative to it.
std::map<std::string, std::string> filesUnder(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = readFile(e.path());
  return files;
}

const std::string kPaper3 = "/scenarios/paper/three_cable_feedforward.yaml";

/// `run` of the paper's 3-cable case, short, exact allocator, no rendering.
std::string shortRun(const fs::path& out, double duration_s = 0.02) {
  return "run " + sh(sourceDir() + kPaper3) + " --out " + sh(out.string()) +
         " --set allocator.method=exact --set simulation.duration=" + std::to_string(duration_s) +
         " --quiet --no-render";
}

/// A user's folder: names a run or a sweep writes (report.html, video.mp4,
/// plots/, frames/, cases/), and others.
void fillUserFolder(const fs::path& dir) {
  writeFile(dir / runfiles::kPlots / "my_figure.png", "my figure");
  writeFile(dir / runfiles::kFrames / "keep.txt", "keep");
  writeFile(dir / runfiles::kReport, "<html>mine</html>");
  writeFile(dir / runfiles::kVideo, "my video");
  writeFile(dir / sweep::kCasesDir / "mine" / "data.txt", "my data");
  writeFile(dir / "notes.txt", "notes");
}

/// A two-case sweep of the short paper case, its file in `dir`.
fs::path twoCaseSweep(const fs::path& dir, const std::string& name = "two") {
  const fs::path file = dir / (name + ".yaml");
  writeFile(file, "name: " + name + "\nbase: " + sourceDir() + kPaper3 +
                      "\nset: {allocator.method: exact, simulation.duration: 0.02}\n"
                      "axes:\n  grid:\n    controller.kp: [500, 1000]\n");
  return file;
}

// =========================================== 1. output folders keep the user's files

TEST(OutputFolders, ARunIntoAUsersFolderIsRefusedAndDeletesNothing) {
  const fs::path dir = freshDir("userdir");
  fillUserFolder(dir);
  const auto before = filesUnder(dir);
  std::string out;
  EXPECT_EQ(runCli(shortRun(dir), out), 2) << out;
  EXPECT_THAT(out, HasSubstr("not empty"));
  EXPECT_THAT(out, HasSubstr("--force"));
  EXPECT_EQ(filesUnder(dir), before) << "the user's files must survive byte for byte";
  EXPECT_FALSE(fs::exists(dir / runfiles::kTimeSeries)) << "nothing is simulated into a refused folder";
  fs::remove_all(dir);
}

TEST(OutputFolders, ForceWritesBesideTheUsersFilesAndRemovesNoneOfThem) {
  const fs::path dir = freshDir("userforce");
  writeFile(dir / "notes.txt", "notes");
  writeFile(dir / "data" / "mine.csv", "1,2,3");
  const auto before = filesUnder(dir);
  std::string out;
  ASSERT_EQ(runCli(shortRun(dir) + " --force", out), 0) << out;
  EXPECT_TRUE(fs::is_regular_file(dir / runfiles::kTimeSeries)) << out;
  for (const auto& [name, bytes] : before) EXPECT_EQ(readFile(dir / name), bytes) << name << " changed";
  // A second run into the folder, now the run's, needs no --force and still
  // keeps the user's files.
  ASSERT_EQ(runCli(shortRun(dir), out), 0) << out;
  for (const auto& [name, bytes] : before) EXPECT_EQ(readFile(dir / name), bytes) << name << " changed";
  fs::remove_all(dir);
}

TEST(OutputFolders, ForceStillRefusesToOverwriteAUsersFileOfAnOutputsName) {
  const fs::path dir = freshDir("userclash");
  fillUserFolder(dir);
  const auto before = filesUnder(dir);
  std::string out;
  EXPECT_EQ(runCli(shortRun(dir) + " --force", out), 2) << out;
  EXPECT_THAT(out, HasSubstr("would be overwritten"));
  EXPECT_EQ(filesUnder(dir), before);
  fs::remove_all(dir);
}

TEST(OutputFolders, ANewRunRemovesOnlyWhatTheEarlierRunListed) {
  // The earlier run rendered a report; the new one renders none, so the old
  // report (of another run) goes; the user's notes stay.
  const fs::path dir = freshDir("ownrerun");
  std::string out;
  const std::string run = "run " + sh(sourceDir() + kPaper3) + " --out " + sh(dir.string()) +
                          " --set allocator.method=exact --set simulation.duration=0.02 --quiet";
  ASSERT_EQ(runCli(run + " --no-video", out), 0) << out;
  ASSERT_TRUE(fs::is_regular_file(dir / runfiles::kReport)) << out;
  writeFile(dir / "notes.txt", "notes");
  ASSERT_EQ(runCli(run + " --no-render", out), 0) << out;
  EXPECT_FALSE(fs::exists(dir / runfiles::kReport)) << "the earlier run's report survived";
  EXPECT_FALSE(fs::exists(dir / runfiles::kPlots));
  EXPECT_EQ(readFile(dir / "notes.txt"), "notes");
  const auto manifest = nlohmann::json::parse(readFile(dir / runfiles::kRunManifest));
  EXPECT_EQ(manifest["kind"], "run");
  EXPECT_THAT(manifest["files"].get<std::vector<std::string>>(), Not(::testing::Contains(runfiles::kReport)));
  fs::remove_all(dir);
}

TEST(OutputFolders, RootHomeCurrentAndParentFoldersAreRefused) {
  const fs::path cwd = freshDir("cwd") / "a" / "b";
  fs::create_directories(cwd);
  const char* home = std::getenv("HOME");
  std::vector<std::string> refused = {"/", ".", "..", "../..", "./", ""};
  if (home && *home) refused.push_back(home);
  for (const std::string& where : refused) {
    std::string out;
    EXPECT_EQ(runCli("run " + sh(sourceDir() + kPaper3) + " --out " + sh(where) +
                         " --set simulation.duration=0.01 --quiet --no-render",
                     out, cwd),
              2)
        << "--out '" << where << "': " << out;
    EXPECT_THAT(out, HasSubstr("must not be")) << where;
  }
  EXPECT_FALSE(fs::exists("/" + runfiles::kSummary)) << "a run wrote into /";
  EXPECT_TRUE(fs::is_empty(cwd)) << "a run wrote into the current folder";
  fs::remove_all(cwd.parent_path().parent_path());
}

TEST(OutputFolders, ASweepIntoAUsersFolderIsRefusedAndDeletesNothing) {
  const fs::path work = freshDir("sweepuser");
  const fs::path file = twoCaseSweep(work);
  const fs::path dir = work / "ud";
  fillUserFolder(dir);
  const auto before = filesUnder(dir);
  std::string out;
  EXPECT_EQ(runCli("sweep " + sh(file.string()) + " --out " + sh(dir.string()) + " --quiet --no-render -j 1", out), 2)
      << out;
  EXPECT_THAT(out, HasSubstr("not empty"));
  EXPECT_EQ(filesUnder(dir), before);
  fs::remove_all(work);
}

TEST(OutputFolders, SweepAndScenarioNamesAreSingleFolderNames) {
  const fs::path work = freshDir("names");
  for (const std::string name : {"../evil", "..", "a/b", "."}) {
    const fs::path file = work / "bad.yaml";
    writeFile(file, "name: \"" + name + "\"\nbase: " + sourceDir() + kPaper3 +
                        "\naxes:\n  grid:\n    controller.kp: [500, 1000]\n");
    std::string out;
    EXPECT_EQ(runCli("sweep " + sh(file.string()) + " --quiet --no-render -j 1", out, work), 2) << name << ": " << out;
    EXPECT_THAT(out, HasSubstr("name: must not")) << name;
    EXPECT_EQ(runCli("run " + sh(sourceDir() + kPaper3) + " --set name=" + sh(name) + " --quiet --no-render", out, work),
              2)
        << name << ": " << out;
  }
  EXPECT_FALSE(fs::exists(work.parent_path() / "evil"));
  EXPECT_FALSE(fs::exists(work / "out")) << "nothing is written for a refused name";
  fs::remove_all(work);
}

TEST(OutputFolders, AnEmptyOutIsRefusedNotReplacedByTheDefault) {
  const fs::path work = freshDir("emptyout");
  fs::create_directories(work);
  std::string out;
  EXPECT_EQ(runCli("run " + sh(sourceDir() + kPaper3) + " --out '' --set simulation.duration=0.01 --quiet --no-render",
                   out, work),
            2)
      << out;
  EXPECT_THAT(out, HasSubstr("--out \"\": must not be empty"));
  EXPECT_FALSE(fs::exists(work / "out"));
  fs::remove_all(work);
}

TEST(OutputFolders, PlotsACompareReportDrewIntoARunFolderAreTheRunsOutputs) {
  // `cddr report` draws the plots of a run that has none into its folder;
  // the next run into that folder takes them for its own, not the user's.
  const fs::path work = freshDir("reportplots");
  const fs::path dir = work / "a";
  std::string out;
  ASSERT_EQ(runCli(shortRun(dir), out), 0) << out;
  ASSERT_EQ(runCli("report " + sh(dir.string()) + " --out " + sh((work / "cmp").string()), out), 0) << out;
  ASSERT_TRUE(fs::is_directory(dir / runfiles::kPlots)) << out;
  EXPECT_EQ(runCli(shortRun(dir), out), 0) << out;
  EXPECT_FALSE(fs::exists(dir / runfiles::kPlots)) << "the earlier plots describe another run";
  fs::remove_all(work);
}

// ================================================ 2. one writer per folder

TEST(OneWriter, ASecondRunIntoAHeldFolderIsRefusedAtOnceNamingTheHolder) {
  const fs::path dir = freshDir("twowriters");
  const fs::path logA = dir.string() + ".a.log";
  // a: a long run (seconds of pre-flight and integration), 3 cables; b: 4
  // cables into the same folder while a holds it; then a is stopped.
  const pid_t a = spawnCli({"run", sourceDir() + kPaper3, "--out", dir.string(), "--set", "simulation.model=reduced",
                            "--set", "simulation.duration=5000", "--set", "output.sample_hz=0.01", "--no-render",
                            "--quiet"},
                           logA);
  for (int i = 0; i < 6000 && !fs::exists(dir / runfiles::kRunManifest); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::string out;
  const auto start = std::chrono::steady_clock::now();
  const int rcB = runCli("run " + sh(sourceDir() + "/scenarios/paper/four_cable_feedforward.yaml") + " --out " +
                             sh(dir.string()) + " --set allocator.method=exact --set simulation.duration=0.02 --quiet "
                             "--no-render",
                         out);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ::kill(a, SIGINT);
  const int rcA = waitCli(a, 60);
  EXPECT_EQ(rcB, 2) << out;
  EXPECT_THAT(out, HasSubstr("in use by cddr pid " + std::to_string(a) + " on host " + sweep::hostName()));
  // "At once": the refusal comes before b builds its plant or simulates; a
  // generous bound for a loaded machine.
  EXPECT_LT(waited, 5.0);
  EXPECT_EQ(rcA, 1) << readFile(logA);
  // a's outputs are whole and all a's: 3 cables in the CSV and the summary.
  const auto j = nlohmann::json::parse(readFile(dir / runfiles::kSummary));
  EXPECT_EQ(j["failure_kind"], "interrupted");
  EXPECT_EQ(j["motors"].size(), 3u);
  const std::string header = readFile(dir / runfiles::kTimeSeries).substr(0, 4000);
  EXPECT_THAT(header, HasSubstr("t3_N"));
  EXPECT_THAT(header, Not(HasSubstr("t4_N")));
  EXPECT_NE(readFile(dir / runfiles::kScenario).find("three_cable_feedforward"), std::string::npos);
  fs::remove_all(dir);
  fs::remove(logA);
}

TEST(OneWriter, ASecondSweepIntoAHeldFolderIsRefused) {
  const fs::path work = freshDir("twosweeps");
  const fs::path file = work / "long.yaml";
  writeFile(file, "name: long\nbase: " + sourceDir() + kPaper3 +
                      "\nset: {simulation.model: reduced, simulation.duration: 5000, output.sample_hz: 0.01}\n"
                      "axes:\n  grid:\n    controller.kp: [500, 1000]\n");
  const fs::path dir = work / "same";
  const fs::path log = work / "a.log";
  const pid_t a = spawnCli({"sweep", file.string(), "--out", dir.string(), "--quiet", "--no-render", "-j", "1"}, log);
  for (int i = 0; i < 6000 && !fs::exists(dir / sweep::kPlanFile); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::string out;
  const int rcB = runCli("sweep " + sh(twoCaseSweep(work, "other").string()) + " --out " + sh(dir.string()) +
                             " --quiet --no-render -j 1",
                         out);
  ::kill(a, SIGINT);
  const int rcA = waitCli(a, 60);
  EXPECT_EQ(rcB, 2) << out;
  EXPECT_THAT(out, HasSubstr("in use by cddr pid " + std::to_string(a)));
  EXPECT_EQ(rcA, 1) << readFile(log);
  // a's plan and table: its own two cases, none of b's.
  EXPECT_THAT(readFile(dir / sweep::kPlanFile), HasSubstr("\"long\""));
  EXPECT_THAT(readFile(dir / sweep::kPlanFile), Not(HasSubstr("\"other\"")));
  EXPECT_EQ(csvRows(dir / sweep::kSweepCsv), 2);
  fs::remove_all(work);
}

// ================================================== 3. honest completion

TEST(HonestCompletion, GridsBeyondTheBoundsAreRefusedAtLoadWithTheFigure) {
  struct Case {
    std::string sets, expected;
  };
  const std::vector<Case> cases = {
      {"--set simulation.duration=1e20 --set output.sample_hz=1", "simulation.duration: must be <= 1e7"},
      {"--set simulation.duration=1e300", "simulation.duration: must be <= 1e7"},
      {"--set output.sample_hz=4e20", "output.sample_hz: must be <= 1e6"},
      // 1e9 rows: above the 1e8-row cap.
      {"--set simulation.duration=1e5 --set output.sample_hz=1e4", "gives 1e+09 rows of timeseries.csv"},
      // 9e7 rows of the 3-cable layout: about 5e10 bytes, above 2e10.
      {"--set simulation.duration=1e4 --set output.sample_hz=9000", "GB (9e+07 rows of"},
  };
  for (const Case& c : cases) {
    const fs::path dir = freshDir("grid");
    std::string out;
    EXPECT_EQ(runCli("run " + sh(sourceDir() + kPaper3) + " --out " + sh(dir.string()) + " " + c.sets +
                         " --quiet --no-render",
                     out),
              2)
        << c.sets << ": " << out;
    EXPECT_THAT(out, HasSubstr(c.expected)) << c.sets;
    // No 300-digit figure: every line of the message is short.
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) EXPECT_LT(line.size(), 400u) << line;
    EXPECT_FALSE(fs::exists(dir / runfiles::kSummary)) << c.sets << ": a refused run wrote a summary";
    fs::remove_all(dir);
  }
}

TEST(HonestCompletion, CompletedMeansThePlantReachedTheDuration) {
  const fs::path dir = freshDir("completed");
  std::string out;
  ASSERT_EQ(runCli(shortRun(dir, 0.05) + " --set output.sample_hz=30", out), 0) << out;
  const auto j = nlohmann::json::parse(readFile(dir / runfiles::kSummary));
  EXPECT_TRUE(j["completed"].get<bool>());
  // The grid k / 30 Hz stops at 1/30 s; the last row is at the duration.
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 0.05);
  EXPECT_EQ(csvRows(dir / runfiles::kTimeSeries), 3);  // t = 0, 1/30, 0.05
  fs::remove_all(dir);
}

// ============================================ 4. --resume sees an edited base

TEST(Resume, AnEditedBaseOrSweepFileIsRefusedNamingTheFile) {
  const fs::path work = freshDir("resume");
  const fs::path base = work / "base.yaml";
  writeFile(base, readFile(sourceDir() + kPaper3));
  const fs::path file = work / "sw.yaml";
  writeFile(file, "name: sw\nbase: base.yaml\nset: {allocator.method: exact, simulation.duration: 0.02}\n"
                  "axes:\n  grid:\n    controller.kp: [500, 1000]\n");
  const fs::path dir = work / "out";
  const std::string sweep = "sweep " + sh(file.string()) + " --out " + sh(dir.string()) + " --quiet --no-render -j 1";
  std::string out;
  ASSERT_EQ(runCli(sweep, out), 0) << out;
  ASSERT_EQ(runCli(sweep + " --resume", out), 0) << "an unchanged sweep resumes: " << out;
  // The base edited: the kept cases were run with the old one.
  writeFile(base, readFile(base) + "# edited\n");
  EXPECT_EQ(runCli(sweep + " --resume", out), 2) << out;
  EXPECT_THAT(out, HasSubstr("`" + fs::absolute(base).lexically_normal().string() + "` changed"));
  writeFile(base, readFile(sourceDir() + kPaper3));
  ASSERT_EQ(runCli(sweep + " --resume", out), 0) << "the base put back: " << out;
  writeFile(file, readFile(file) + "# edited\n");
  EXPECT_EQ(runCli(sweep + " --resume", out), 2) << out;
  EXPECT_THAT(out, HasSubstr("sw.yaml` changed"));
  fs::remove_all(work);
}

// ================================================= 5. signals act at once

/// The bound the program keeps: a stop signal ends the run within 0.2 s in
/// every phase. Asserted with a factor of 10 for a loaded test machine, 50
/// under AddressSanitizer (the
/// bound itself is not a CI timing).
constexpr double kSignalBound_s = 0.2;
#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer (tools/sanitize.sh) every step and frame of the
// program is several times slower; the bound itself is the same.
constexpr double kSignalSlack = 50;
#else
constexpr double kSignalSlack = 10;
#endif

struct Stopped {
  int rc = -1;
  double after_s = 0;  ///< from the signal to the exit
  std::string log;
  fs::path dir;
};

/// Starts `run ARGS --out DIR`, waits until `ready(dir)` (or `delay_s`),
/// sends `sig` and measures the time to the exit.
Stopped stopRun(const std::string& name, std::vector<std::string> args, int sig,
                const std::function<bool(const fs::path&)>& ready) {
  Stopped r;
  r.dir = freshDir(name);
  const fs::path log = r.dir.string() + ".log";
  args.insert(args.begin(), {"run", sourceDir() + kPaper3, "--out", r.dir.string(), "--no-render",
                             "--progress-every", "0"});
  const pid_t pid = spawnCli(args, log);
  // Up to 120 s for the run to be ready (loading and the pre-flight take
  // tens of seconds under the sanitizers).
  for (int i = 0; i < 24000 && !ready(r.dir); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto start = std::chrono::steady_clock::now();
  ::kill(pid, sig);
  r.rc = waitCli(pid, 60);
  r.after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.log = readFile(log);
  fs::remove(log);
  return r;
}

/// The folder has been claimed (the run is past loading).
bool claimed(const fs::path& dir) { return fs::exists(dir / runfiles::kRunManifest); }
/// The run is integrating: its progress line (its log, DIR.log) shows the row at t = 0.
bool integrating(const fs::path& dir) {
  return readFile(dir.string() + ".log").find("cddr: three_cable_feedforward: t = ") != std::string::npos;
}

void expectInterrupted(const Stopped& r, const char* signal) {
  EXPECT_EQ(r.rc, 1) << r.log;
  EXPECT_LT(r.after_s, kSignalBound_s * kSignalSlack) << "the run took that long to answer " << signal;
  EXPECT_THAT(r.log, HasSubstr(std::string("interrupted by ") + signal));
  const auto j = nlohmann::json::parse(readFile(r.dir / runfiles::kSummary));
  EXPECT_FALSE(j["completed"].get<bool>());
  EXPECT_EQ(j["failure_kind"], "interrupted");
  // The summary is complete: every number of the contract is there.
  for (const auto& n : runfiles::summaryNumbers()) EXPECT_TRUE(j.contains(n.key)) << n.key;
  EXPECT_GE(csvRows(r.dir / runfiles::kTimeSeries), 1);
  for (const auto& e : fs::directory_iterator(r.dir)) EXPECT_NE(e.path().extension(), ".part") << e.path();
}

TEST(Signals, SigintWhileLoadingEndsAtOnceWritingNothing) {
  // 1e5 s: the loader samples the reference every 1 ms over it (1e8
  // samples, tens of seconds).
  const fs::path dir = freshDir("sig_load");
  const fs::path log = dir.string() + ".log";
  const pid_t pid = spawnCli({"run", sourceDir() + kPaper3, "--out", dir.string(), "--set", "simulation.duration=1e5",
                              "--set", "output.sample_hz=1", "--no-render", "--quiet"},
                             log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto start = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  const int rc = waitCli(pid, 60);
  const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string out = readFile(log);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_LT(after, kSignalBound_s * kSignalSlack);
  EXPECT_THAT(out, HasSubstr("interrupted by SIGINT while loading"));
  EXPECT_FALSE(fs::exists(dir)) << "a run interrupted while loading claimed no folder";
  fs::remove(log);
}

TEST(Signals, SigintDuringThePreflightEndsTheRunAtOnce) {
  // 1e4 s at 1 ms: 1e7 pre-flight samples, seconds of work after a 1.5 s load.
  const auto r = stopRun("sig_pre", {"--set", "simulation.duration=1e4", "--set", "output.sample_hz=1", "--set",
                                     "allocator.method=exact"},
                         SIGINT, [](const fs::path& d) {
                           if (!claimed(d)) return false;
                           std::this_thread::sleep_for(std::chrono::milliseconds(300));
                           return true;
                         });
  expectInterrupted(r, "SIGINT");
  const auto j = nlohmann::json::parse(readFile(r.dir / runfiles::kSummary));
  EXPECT_EQ(j["preflight"], "interrupted");
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 0.0);
  fs::remove_all(r.dir);
}

/// `plant` is a --set list that chooses the plant: the reduced plant with
/// Ipopt's tensions (~400x real time), or the Simbody plant (event-driven
/// or time-stepping; a few times real time, so its 100 s between rows are
/// tens of seconds of wall time: only a check at its steps stops it in time).
void expectStopBetweenSamples(int sig, const char* name, std::vector<std::string> plant = {"simulation.model=reduced"}) {
  // One row per 100 s: the signal comes between rows, long before the end.
  std::vector<std::string> args = {"--set", "simulation.duration=1000", "--set", "output.sample_hz=0.01"};
  for (const std::string& p : plant) args.insert(args.end(), {"--set", p});
  const auto r = stopRun(std::string("sig_int_") + name + std::to_string(plant.size()), args,
                         sig, [](const fs::path& d) {
                           if (!integrating(d)) return false;
                           std::this_thread::sleep_for(std::chrono::milliseconds(200));
                           return true;
                         });
  expectInterrupted(r, name);
  // The last row is the last step reached, off the grid; the summary's
  // times are that row's.
  const auto j = nlohmann::json::parse(readFile(r.dir / runfiles::kSummary));
  std::ifstream csv(r.dir / runfiles::kTimeSeries);
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  const double tLast = std::stod(last.substr(0, last.find(',')));
  EXPECT_GT(tLast, 0.0);
  EXPECT_LT(tLast, 1000.0);
  // Off the grid k x 100 s: the run stopped between two samples, at a step
  // (to within round-off of the time, 1e-6 s).
  const double offGrid = std::fmod(tLast, 100.0);
  EXPECT_TRUE(offGrid > 1e-6 && offGrid < 100.0 - 1e-6) << "the last row t = " << tLast << " s is a grid point";
  EXPECT_NEAR(j["duration_s"].get<double>(), tLast, 1e-9 * std::max(1.0, tLast));
  EXPECT_NEAR(j["failure_time_s"].get<double>(), tLast, 1e-9 * std::max(1.0, tLast));
  fs::remove_all(r.dir);
}

TEST(Signals, SigintBetweenOutputSamplesEndsTheRunAtTheLastStep) { expectStopBetweenSamples(SIGINT, "SIGINT"); }
TEST(Signals, SigtermBetweenOutputSamplesEndsTheRunAtTheLastStep) { expectStopBetweenSamples(SIGTERM, "SIGTERM"); }
TEST(Signals, SighupEndsTheRunLikeSigintAndLeavesNoPartFiles) { expectStopBetweenSamples(SIGHUP, "SIGHUP"); }
TEST(Signals, SigintBetweenOutputSamplesEndsASimbodyRunAtTheLastStep) {
  expectStopBetweenSamples(SIGINT, "SIGINT", {"simulation.model=simbody", "allocator.method=exact"});
}
TEST(Signals, SigintBetweenOutputSamplesEndsATimeSteppingRunAtTheLastStep) {
  expectStopBetweenSamples(SIGINT, "SIGINT",
                           {"simulation.model=simbody", "allocator.method=exact", "simulation.integrator=time_stepping"});
}

TEST(Signals, SigintWhileRenderingEndsTheRenderingAtOnceAndKeepsTheRun) {
  // 10 s at 30 fps: 300 frames and an H.264 encode, seconds of rendering.
  Stopped r;
  r.dir = freshDir("sig_render");
  const fs::path log = r.dir.string() + ".log";
  const pid_t pid = spawnCli({"run", sourceDir() + kPaper3, "--out", r.dir.string(), "--set", "allocator.method=exact",
                              "--set", "simulation.duration=10", "--set", "simulation.model=reduced", "--quiet"},
                             log);
  // Rendering has begun once the summary is written (before the frames).
  for (int i = 0; i < 12000 && !fs::exists(r.dir / runfiles::kSummary); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto start = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  r.rc = waitCli(pid, 60);
  r.after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.log = readFile(log);
  EXPECT_EQ(r.rc, 1) << r.log;
  EXPECT_LT(r.after_s, kSignalBound_s * kSignalSlack);
  EXPECT_THAT(r.log, HasSubstr("rendering interrupted by SIGINT"));
  const auto j = nlohmann::json::parse(readFile(r.dir / runfiles::kSummary));
  EXPECT_TRUE(j["completed"].get<bool>()) << "the simulation itself completed";
  EXPECT_EQ(j["rendering"], "interrupted by SIGINT");
  EXPECT_FALSE(fs::exists(r.dir / runfiles::kVideo)) << "a video cut short was left";
  fs::remove_all(r.dir);
  fs::remove(log);
}

TEST(Signals, SighupStopsASweepAndItsRunningCaseAtOnce) {
  const fs::path work = freshDir("sig_sweep");
  const fs::path file = work / "long.yaml";
  writeFile(file, "name: long\nbase: " + sourceDir() + kPaper3 +
                      "\nset: {simulation.model: reduced, simulation.duration: 5000, output.sample_hz: 0.01}\n"
                      "axes:\n  grid:\n    controller.kp: [500]\n");
  const fs::path dir = work / "out";
  const fs::path log = work / "sweep.log";
  const pid_t pid = spawnCli({"sweep", file.string(), "--out", dir.string(), "--no-render", "-j", "1"}, log);
  // The case runs once its temporary folder has its run manifest (loaded).
  auto running = [&] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / sweep::kCasesDir, ec))
      if (fs::exists(e.path() / runfiles::kRunManifest)) return true;
    return false;
  };
  for (int i = 0; i < 6000 && !running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto start = std::chrono::steady_clock::now();
  ::kill(pid, SIGHUP);
  const int rc = waitCli(pid, 60);
  const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(rc, 1) << readFile(log);
  // The pool asks the case to stop and collects: a generous factor for the
  // collection and a loaded machine.
  EXPECT_LT(after, 2 * kSignalBound_s * kSignalSlack) << readFile(log);
  const std::string record = readFile(dir / sweep::kCasesDir / "0000" / sweep::kCaseFile);
  EXPECT_THAT(record, HasSubstr("interrupted")) << record;
  fs::remove_all(work);
}

TEST(Signals, AStepBoundTurnsAStuckIntegrationIntoAFailureWithItsReason) {
  // The reduced plant with at most 3 steps between two samples 0.5 s apart:
  // the circle needs more, so the run fails there and says why.
  auto m = scenario::load(sourceDir() + kPaper3, {"simulation.model=reduced", "allocator.method=exact",
                                                  "simulation.duration=1", "output.sample_hz=2"});
  SimulationOptions opt = m.scenario.simulation;
  opt.max_steps_per_interval = 3;
  const SimulationResult r = m.makePlant()->simulate(opt);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.failure_kind, "integrator");
  EXPECT_THAT(r.failure, HasSubstr("more than 3 integrator steps between t = 0"));
  // With the default bound the same run completes.
  opt.max_steps_per_interval = SimulationOptions{}.max_steps_per_interval;
  EXPECT_TRUE(m.makePlant()->simulate(opt).completed);
}

TEST(Signals, AStepBoundTurnsAStuckSimbodyIntegrationIntoAFailureWithItsReason) {
  // The same on the Simbody plant (event-driven: its error control takes
  // many more than 3 steps over 0.5 s of the circle).
  auto m = scenario::load(sourceDir() + kPaper3, {"simulation.model=simbody", "allocator.method=exact",
                                                  "simulation.duration=1", "output.sample_hz=2"});
  SimulationOptions opt = m.scenario.simulation;
  opt.max_steps_per_interval = 3;
  const SimulationResult r = m.makePlant()->simulate(opt);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.failure_kind, "integrator");
  EXPECT_THAT(r.failure, HasSubstr("more than 3 integrator steps between t = 0"));
  opt.max_steps_per_interval = SimulationOptions{}.max_steps_per_interval;
  EXPECT_TRUE(m.makePlant()->simulate(opt).completed);
}

// ======================================= 6. the figures of a failed run

TEST(FailedRunFigures, TimesAreThoseOfTheRowsWrittenAndTheMessageSaysTheLastRow) {
  // A run stopped by its caller between samples: the plant's events (none
  // here) and the rows agree; slack and outside times are never negative and
  // "outputs up to" is the CSV's last time.
  const fs::path dir = freshDir("failfig");
  std::string out;
  // K_P = 1e9 at 1 kHz on the reduced plant: non-finite or stopped early.
  const int rc = runCli("run " + sh(sourceDir() + kPaper3) + " --out " + sh(dir.string()) +
                            " --set controller.kp=1e9 --set controller.rate_hz=1000 --set output.sample_hz=200"
                            " --set allocator.method=exact --set simulation.duration=0.2 --quiet --no-render",
                        out);
  ASSERT_EQ(rc, 1) << out;
  const auto j = nlohmann::json::parse(readFile(dir / runfiles::kSummary));
  EXPECT_GE(j["slack_time_s"].get<double>(), 0.0);
  EXPECT_GE(j["outside_time_s"].get<double>(), 0.0);
  EXPECT_GE(j["duration_s"].get<double>(), 0.0);
  std::ifstream csv(dir / runfiles::kTimeSeries);
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  const double tLast = std::stod(last.substr(0, last.find(',')));
  // The CSV has 10 significant digits.
  EXPECT_NEAR(j["duration_s"].get<double>(), tLast, 1e-9 * std::abs(tLast));
  // The last row is the last state reached: the plant's failure time.
  EXPECT_NEAR(j["failure_time_s"].get<double>(), tLast, 1e-9 * std::abs(tLast));
  EXPECT_GT(tLast, 0.0) << "the run failed between samples; its last state is past t = 0";
  char expected[64];
  std::snprintf(expected, sizeof expected, "outputs up to t = %.6g s", tLast);
  EXPECT_THAT(out, HasSubstr(expected));
  // Slack time summed over the cables cannot exceed cables x the rows' span.
  EXPECT_LE(j["slack_time_s"].get<double>(), 3 * tLast + 1e-12);
  fs::remove_all(dir);
}

TEST(FailedRunFigures, SlackEventsAfterTheLastRowDoNotCount) {
  // A plant's events past the last row (it failed between samples) are
  // outside the rows written: slack time stops at the last row, >= 0.
  auto m = scenario::load(sourceDir() + kPaper3, {"simulation.model=reduced", "allocator.method=exact"});
  SimulationResult r;
  PlantSample row;
  row.tension_N = VecN::Constant(3, 1.0);
  row.control.tension_cmd_N = row.tension_N;
  row.control.tau_Nm = row.tension_N;
  row.betad_radps = VecN::Zero(3);
  row.slack.assign(3, 0);
  r.samples.push_back(row);  // t = 0 only
  r.events.push_back({0.0031, 0, CableEventKind::Slack, 0});
  r.events.push_back({0.0062, 0, CableEventKind::Taut, 0});
  const runner::Summary s = runner::summarize(m, r, 0.1);
  EXPECT_EQ(s.slack_time_s, 0.0) << "slack after the last row counted";
  EXPECT_EQ(s.slack_events, 0);
}

// ============================================ 7. input words are not changed

TEST(GcodeWords, AWordWithAFractionIsAnErrorNamingTheLine) {
  for (const std::string word : {"G90.1", "G2.9", "G0.6", "G20.5", "M2.5"}) {
    const std::string program = "G21 G90\nG1 X0 Y0 F600\n" + word + "\nG1 X10 Y0\n";
    try {
      scenario::parseGcode(program, "p.gcode", Vec2::Zero());
      ADD_FAILURE() << word << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), HasSubstr("p.gcode:3: unsupported word " + word)) << word;
    }
  }
  // A whole number written with a fraction of zero is the same command.
  EXPECT_NO_THROW(scenario::parseGcode("G21 G90.0\nG1.0 X10 Y0 F600\n", "p.gcode", Vec2::Zero()));
}

// =============================================== 8. checks that cannot be bypassed

/// `check` of the paper case with `sets`; its exit status and output.
int check(const std::string& sets, std::string& out, const std::string& file = "") {
  return runCli("check " + sh(file.empty() ? sourceDir() + kPaper3 : file) + " " + sets, out);
}

TEST(Bypass, AConstantSpeedCircleAfterAHoldFailsTheVelocityJoin) {
  // The circle reports v = 0 exactly at its t = 0 and 0.628 m/s just after;
  // the join is judged on both sides, not on that one value.
  const fs::path work = freshDir("seqjoin");
  const fs::path file = work / "seq.yaml";
  writeFile(file, "name: seq\ntrajectory:\n  type: sequence\n  segments:\n"
                  "    - {type: hold, center: [0.2, 0], duration: 0.5}\n"
                  "    - {type: circle, center: [0, 0], radius: 0.2, period: 2.0, profile: constant}\n"
                  "allocator: {method: exact}\nsimulation: {model: reduced, duration: 2}\n");
  std::string out;
  EXPECT_EQ(check("", out, file.string()), 2) << out;
  EXPECT_THAT(out, HasSubstr("seq.yaml:4: trajectory.segments: sequence: join 1 (piece 1 -> piece 2)"));
  EXPECT_THAT(out, HasSubstr("0.628319 m/s apart"));
  // The same circle from rest (bang_bang) joins the hold.
  writeFile(file, readFile(file).replace(readFile(file).find("constant"), 8, "bang_bang"));
  EXPECT_EQ(check("", out, file.string()), 0) << out;
  fs::remove_all(work);
}

TEST(Bypass, TimesStepsAndLimitsThatWouldMakeTheReferenceInfiniteAreRefused) {
  const std::string wp = "--set trajectory.type=waypoints --set 'trajectory.points=[[0,0],[0.1,0]]' ";
  const std::string lines = "--set trajectory.type=lines --set 'trajectory.points=[[0,0],[0.1,0]]' ";
  struct Case {
    std::string sets, expected;
  };
  const std::vector<Case> cases = {
      {wp + "--set 'trajectory.times=[0, 1e300]'", "the times must be at most 1e+07 s"},
      {wp + "--set 'trajectory.times=[0, 1e-300]'", "at least 1e-06 s apart"},
      {lines + "--set trajectory.max_speed=1e300", "trajectory.max_speed: must be <= 1e3"},
      {lines + "--set trajectory.max_acceleration=1e300", "trajectory.max_acceleration: must be <= 1e6"},
      {lines + "--set trajectory.speed_profile=s_curve --set trajectory.max_jerk=1e300",
       "trajectory.max_jerk: must be <= 1e9"},
      {"--set 'robot.anchors=[[1e300,0],[0,1e300],[-1e300,-1e300]]'", "has a coordinate beyond 1000 m"},
  };
  for (const Case& c : cases) {
    std::string out;
    EXPECT_EQ(check(c.sets, out), 2) << c.sets << ": " << out;
    EXPECT_THAT(out, HasSubstr(c.expected)) << c.sets;
    EXPECT_THAT(out, Not(HasSubstr("coincides"))) << c.sets;
  }
}

TEST(Bypass, APlatformAngleOfABillionDegreesIsRefused) {
  // theta0_deg 1e9 took 115 s to answer Ctrl-C; ten turns is the bound.
  std::string out;
  EXPECT_EQ(check("--set trajectory.orientation.theta0_deg=1e9", out,
                  sourceDir() + "/scenarios/platform/rectangle_crossed.yaml"),
            2)
      << out;
  EXPECT_THAT(out, HasSubstr("trajectory.orientation.theta0_deg: must be within ±3600"));
  EXPECT_EQ(check("--set trajectory.orientation.amplitude_deg=-1e9", out,
                  sourceDir() + "/scenarios/platform/rectangle_crossed.yaml"),
            2)
      << out;
}

TEST(Bypass, APathCsvStepOf1e300IsRefusedNamingTheRow) {
  EXPECT_THAT([] { scenario::parsePathCsv("t,x,y\n0,0,0\n1e-300,0.1,0\n", "p.csv"); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("p.csv:3: time 1e-300 s is 1e-300 s after")));
  EXPECT_THAT([] { scenario::parsePathCsv("t,x,y\n0,0,0\n1e300,0.1,0\n", "p.csv"); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("p.csv:3: time 1e+300 s is beyond")));
  EXPECT_THAT([] { scenario::parsePathCsv("t,x,y\n0,0,0\n1,1e300,0\n", "p.csv"); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("p.csv:3: point (1e+300, 0) has a coordinate")));
}

// ================================================= 9. rules the loader owns

TEST(LoaderRules, TheFrameOriginRuleComesFromTheLoaderWithTheKeyAndIsDocumented) {
  std::string out;
  EXPECT_EQ(check("--set 'robot.anchors=[[0.1,0.1],[1,0.1],[1,1]]' --set 'trajectory.center=[0.7,0.4]' "
                  "--set trajectory.radius=0.05",
                  out),
            2)
      << out;
  EXPECT_THAT(out, HasSubstr("robot.anchors: the origin of frame {0}"));
  EXPECT_THAT(readFile(sourceDir() + "/scenarios/README.md"), HasSubstr("The frame's origin lies inside the polygon"));
}

TEST(LoaderRules, SweepDryRunRunsTheChecksOfTheBuiltModel) {
  // A sequence with a gap passes every single key; only the built model
  // sees it. --dry-run must not call such a sweep valid.
  const fs::path work = freshDir("dryrun");
  writeFile(work / "gap.yaml", "name: gap\ntrajectory:\n  type: sequence\n  segments:\n"
                               "    - {type: hold, center: [0.1, 0], duration: 0.5}\n"
                               "    - {type: hold, center: [0.0, 0], duration: 0.5}\n"
                               "allocator: {method: exact}\nsimulation: {model: reduced, duration: 1}\n");
  writeFile(work / "sw.yaml", "name: sw\nbase: gap.yaml\naxes:\n  grid:\n    controller.kp: [500, 1000]\n");
  std::string out;
  EXPECT_EQ(runCli("sweep " + sh((work / "sw.yaml").string()) + " --dry-run", out), 2) << out;
  EXPECT_THAT(out, HasSubstr("2 of 2 cases are rejected"));
  EXPECT_THAT(out, HasSubstr("gap.yaml:4: trajectory.segments: sequence: join 1"));
  EXPECT_THAT(out, Not(HasSubstr("validates")));
  fs::remove_all(work);
}

// ============================================== 10. messages keep their format

/// Whether `s` is well-formed UTF-8 with no control character but the
/// newline that separates a message's errors (an implementation of its own,
/// not the loader's).
bool cleanMessage(const std::string& s, std::string& why) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n') {
      ++i;
      continue;
    }
    if (c < 0x20 || c == 0x7f) {
      why = "control byte " + std::to_string(c) + " at " + std::to_string(i);
      return false;
    }
    int n = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    if (n < 0 || (n == 1 && c < 0xc2) || i + n >= s.size() + (n == 0 ? 1 : 0)) {
      why = "bad UTF-8 lead byte " + std::to_string(c) + " at " + std::to_string(i);
      return false;
    }
    unsigned cp = n == 0 ? c : c & (0x3f >> n);
    for (int k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) {
        why = "bad UTF-8 continuation at " + std::to_string(i + k);
        return false;
      }
      cp = (cp << 6) | (d & 0x3f);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10ffff)) || (cp >= 0xd800 && cp <= 0xdfff)) {
      why = "overlong or invalid code point at " + std::to_string(i);
      return false;
    }
    if (cp >= 0x80 && cp < 0xa0) {
      why = "C1 control at " + std::to_string(i);
      return false;
    }
    i += n + 1;
  }
  return true;
}

TEST(Messages, EveryMessageOfTheFuzzedInputsIsUtf8WithoutControlCharacters) {
  // Valid inputs of each message path, with random bytes put in (NUL,
  // escapes, bytes that are not UTF-8, half sequences among them); every
  // message any of them gives must be printable. Seeded: reproducible.
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> paths = {
      {"t,x,y\n0,0,0\n1,0.1,0\n2,0.1,0.1\n", [](const std::string& t) { scenario::parsePathCsv(t, "p\x1b.csv"); }},
      {"G21 G90\nG1 X0 Y0 F600\nG2 X10 Y0 I5 J0\nM2\n",
       [](const std::string& t) { scenario::parseGcode(t, "p.gcode", Vec2::Zero()); }},
      {readFile(sourceDir() + kPaper3), [](const std::string& t) { scenario::parse(t, "s.yaml"); }},
      {"name: sw\nbase: " + sourceDir() + kPaper3 + "\naxes:\n  grid:\n    controller.kp: [500, 1000]\n",
       [](const std::string& t) { sweep::parseSweepFile(t, "sw.yaml"); }},
  };
  const std::string nasty[] = {std::string(1, '\0'), "\x1b[31m", "\xff", "\xc3", "\xe2\x82", "\x7f", "\xc2\x85",
                               "\r", "\t", "\xed\xa0\x80", "\xc0\xaf", "\"", "é"};
  std::mt19937 rng(26);
  int messages = 0;
  for (const auto& [valid, parse] : paths) {
    for (int trial = 0; trial < 300; ++trial) {
      std::string text = valid;
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % (text.size() + 1);
        if (rng() % 2) text.insert(at, nasty[rng() % std::size(nasty)]);
        else if (at < text.size()) text[at] = static_cast<char>(rng() % 256);
      }
      try {
        parse(text);
      } catch (const std::exception& e) {
        ++messages;
        std::string why;
        EXPECT_TRUE(cleanMessage(e.what(), why)) << why << " in: " << ::testing::PrintToString(std::string(e.what()));
      }
    }
  }
  EXPECT_GT(messages, 500) << "the fuzzing reached few messages";
}

TEST(Messages, BytesOfAPathFileAreEscapedAndANulDoesNotCutTheMessage) {
  try {
    scenario::parsePathCsv(std::string("t,x,y\n0,0,0\n1,\x1b[31m\xff\0zz,0\n", 24), "p.csv");
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("\\x1b[31m\\xff\\x00zz")) << m;
  }
}

TEST(Messages, BuildTimeRulesNameTheKeyCountFromOneAndAFolderIsNamedAsOne) {
  std::string out;
  // A blend radius that does not fit: the key, the point counted from 1.
  EXPECT_EQ(check("--set trajectory.type=lines --set 'trajectory.points=[[0,0],[0.1,0],[0.1,0.1]]' "
                  "--set trajectory.blend_radius=0.5",
                  out),
            2);
  EXPECT_THAT(out, HasSubstr("trajectory.blend_radius: does not fit the corner at trajectory.points[2]"));
  EXPECT_THAT(out, Not(HasSubstr("points_m")));
  EXPECT_THAT(out, Not(HasSubstr("blend_radius_m")));
  // Repeated waypoints without times.
  EXPECT_EQ(check("--set trajectory.type=waypoints --set 'trajectory.points=[[0,0],[0,0],[0.1,0]]'", out), 2);
  EXPECT_THAT(out, HasSubstr("trajectory.points[2] [0, 0] repeats the point before it"));
  EXPECT_THAT(out, Not(HasSubstr("points_m")));
  // A folder as the path file.
  const fs::path dir = freshDir("pathdir");
  fs::create_directories(dir);
  EXPECT_EQ(check("--set trajectory.type=file --set trajectory.file=" + sh(dir.string()), out), 2);
  EXPECT_THAT(out, HasSubstr("it is a directory, not a file"));
  EXPECT_THAT(out, Not(HasSubstr("0 rows")));
  fs::remove_all(dir);
}

TEST(Messages, AJoinMessageSaysHowFarApartTwoPointsThatPrintEqualAre) {
  const fs::path work = freshDir("join");
  const fs::path file = work / "seq.yaml";
  writeFile(file, "name: seq\ntrajectory:\n  type: sequence\n  segments:\n"
                  "    - {type: hold, center: [0.1, 0], duration: 0.5}\n"
                  "    - {type: hold, center: [0.1000001, 0], duration: 0.5}\n"
                  "allocator: {method: exact}\nsimulation: {model: reduced, duration: 1}\n");
  std::string out;
  EXPECT_EQ(check("", out, file.string()), 2) << out;
  // Both points print as (0.1, 0); the distance tells them apart.
  EXPECT_THAT(out, HasSubstr("1e-07 m apart (to 1e-9 m)"));
  fs::remove_all(work);
}

TEST(Messages, APathFilePointOutsideTheFrameIsNamedOnceWithItsLine) {
  const fs::path work = freshDir("farpoint");
  writeFile(work / "far.gcode", "G21 G90\nG1 X0 Y0 F600\nG1 X900 Y0\n");
  writeFile(work / "far.csv", "t,x,y\n0,0,0\n1,5,0\n");
  for (const auto& [type, file, line] : {std::tuple{"gcode", "far.gcode", 3}, std::tuple{"file", "far.csv", 3}}) {
    writeFile(work / "s.yaml", std::string("name: s\ntrajectory: {type: ") + type + ", file: " + file +
                                   "}\nallocator: {method: exact}\nsimulation: {model: reduced, duration: 1}\n");
    std::string out;
    EXPECT_EQ(check("", out, (work / "s.yaml").string()), 2) << out;
    EXPECT_THAT(out, HasSubstr("trajectory.file: the reference at t = "));
    EXPECT_THAT(out, HasSubstr(std::string(file) + ":" + std::to_string(line) + " holds ["));
    // Once: one error for the point, not a second one for the reference.
    EXPECT_EQ(out.find("must lie strictly inside"), out.rfind("must lie strictly inside")) << out;
  }
  fs::remove_all(work);
}

// ============================================ 11. failures carry their name

TEST(FailureNames, AFileSizeLimitIsAnOutputFailureAndTheCsvEndsOnAWholeRow) {
  const fs::path dir = freshDir("fsize");
  std::string out;
  // 64 KiB per file (ulimit -f counts 1024-byte blocks): the CSV of a 2 s
  // run at 1 kHz (~1 MB) cannot be written; summary.json (~3 KB) can.
  const std::string cmd = "ulimit -f 64; " + std::string(CDDR_BINARY) + " " + shortRun(dir, 2.0);
  FILE* pipe = ::popen(("sh -c " + sh(cmd) + " 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << "killed (SIGXFSZ?): " << out;
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  const auto j = nlohmann::json::parse(readFile(dir / runfiles::kSummary));
  EXPECT_FALSE(j["completed"].get<bool>());
  EXPECT_EQ(j["failure_kind"], "output") << j["failure"];
  EXPECT_THAT(j["failure"].get<std::string>(), HasSubstr("timeseries.csv"));
  const std::string csv = readFile(dir / runfiles::kTimeSeries);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n') << "the CSV ends mid-row";
  EXPECT_LE(csv.size(), 64u * 1024u);
  // Every row has the header's number of fields.
  std::istringstream lines(csv);
  std::string line, last;
  std::getline(lines, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << "row " << rows + 1 << " is cut";
    last = line;
    ++rows;
  }
  ASSERT_GT(rows, 0);
  const double tLast = std::stod(last.substr(0, last.find(',')));
  EXPECT_NEAR(j["duration_s"].get<double>(), tLast, 1e-9 * std::abs(tLast))  // 10 digits in the CSV
      << "the summary's time is not the CSV's last row";
  fs::remove_all(dir);
}

// ================================================== 12. bounded reads

TEST(BoundedReads, DevZeroAsAScenarioOrAPathFileIsRefusedAtTheCap) {
  std::string out;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(runCli("check /dev/zero", out), 2) << out;
  EXPECT_THAT(out, HasSubstr("/dev/zero: cannot read the scenario file: it is larger than 8 MiB"));
  EXPECT_EQ(check("--set trajectory.type=file --set trajectory.file=/dev/zero", out), 2) << out;
  EXPECT_THAT(out, HasSubstr("it is larger than 256 MiB"));
  EXPECT_THAT(out, HasSubstr("CDDR_MAX_PATH_FILE_BYTES"));
  // The cap is configurable: a 1 KiB cap refuses the paper's own file.
  EXPECT_EQ(runCli("check " + sh(sourceDir() + kPaper3), out), 0) << out;
  EXPECT_EQ(runCli("check " + sh(sourceDir() + kPaper3) + " 2>&1; CDDR_MAX_SCENARIO_BYTES=100 " + CDDR_BINARY +
                       " check " + sh(sourceDir() + kPaper3),
                   out),
            2)
      << out;
  EXPECT_THAT(out, HasSubstr("larger than"));
  (void)start;
}

// ======================================= 13. a pre-flight that sees fast features

TEST(Preflight, ALissajousFigureIsSampledAtItsOwnFrequencyNotOnItsZeroCrossings) {
  // At [1000, 500] Hz every 1 ms sample is a zero crossing of both axes
  // (sin(2 pi 1000 k / 1000) = 0): X_R = center at every sample, and the
  // pre-flight passed a reference that needs 2e6 m/s^2 (1 kg: far beyond a
  // 50 N tension ceiling) between them. At 999 Hz it fails
  // on most samples; at its own rate (40 per period of 1000 Hz) so must
  // the 1000 Hz figure.
  const std::vector<std::string> sets = {"trajectory.type=lissajous", "trajectory.frequency=[1000, 500]",
                                         "trajectory.amplitude=[0.05, 0.05]", "trajectory.ramp=0",
                                         "simulation.duration=0.5", "allocator.method=exact",
                                         "allocator.max_tension=50"};
  const auto m = scenario::load(sourceDir() + kPaper3, sets);
  std::string coverage;
  const double step = runner::preflightStep(m.scenario, &coverage);
  EXPECT_DOUBLE_EQ(step, 1.0 / (40 * 1000.0));
  EXPECT_EQ(coverage, "");
  const PreflightReport r = runner::preflightScenario(m);
  EXPECT_FALSE(r.ok()) << "the 1000 Hz figure passed the pre-flight";
  EXPECT_GT(r.failedFraction(), 0.5);
  // The same check every 1 ms sees nothing: what the step fixes.
  EXPECT_TRUE(preflight(*m.controller, 0.5, 1e-3).ok());
}

TEST(Preflight, LinesAndGcodeSayTheirSamplingMayMissFasterFeatures) {
  const auto m = scenario::load(sourceDir() + kPaper3, {"trajectory.type=lines",
                                                        "trajectory.points=[[0, 0], [0.1, 0]]"});
  std::string coverage;
  EXPECT_DOUBLE_EQ(runner::preflightStep(m.scenario, &coverage), 1e-3);
  EXPECT_THAT(coverage, HasSubstr("sampled every 1 ms"));
  EXPECT_THAT(coverage, HasSubstr("may be missed"));
  std::string out;
  EXPECT_EQ(runCli("check " + sh(sourceDir() + kPaper3) +
                       " --set trajectory.type=lines --set 'trajectory.points=[[0, 0], [0.1, 0]]'",
                   out),
            0)
      << out;
  EXPECT_THAT(out, HasSubstr("note: pre-flight sampled every 1 ms"));
}

// ======================================================== 14. small ones

TEST(SmallOnes, ATinyThetaStepIsRefusedBeforeTheSearch) {
  std::string out;
  EXPECT_EQ(runCli("workspace " + sh(sourceDir() + "/scenarios/platform/rectangle_crossed.yaml") +
                       " --theta-step 1e-9 --out " + sh(freshDir("ws").string()),
                   out),
            2)
      << out;
  EXPECT_THAT(out, HasSubstr("--theta-step = 1e-09 deg must be finite and in [0.01, 90]"));
}

TEST(SmallOnes, ANegativeIndexIsRefusedWithAShortMessage) {
  std::string out;
  EXPECT_EQ(runCli("sweep run-case /tmp --index -1", out), 2) << out;
  EXPECT_THAT(out, HasSubstr("--index: -1 must be >= 0"));
  EXPECT_LT(out.size(), 200u) << out;
  EXPECT_EQ(runCli("run x.yaml --progress-every -1", out), 2) << out;
  EXPECT_LT(out.size(), 200u) << out;
}

TEST(SmallOnes, SamplesZeroIsOneErrorNotAlsoAMissingKey) {
  const std::string text = "name: r\nbase: " + sourceDir() + kPaper3 +
                           "\naxes:\n  random:\n    samples: 0\n    seed: 1\n    controller.kp: {uniform: [500, 1000]}\n";
  try {
    sweep::parseSweepFile(text, "r.yaml");
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("samples"));
    EXPECT_THAT(e.what(), Not(HasSubstr("missing `samples`")));
  }
}

TEST(SmallOnes, AnEmptySweepOutIsRefused) {
  const fs::path work = freshDir("sweepemptyout");
  const fs::path file = twoCaseSweep(work);
  std::string out;
  EXPECT_EQ(runCli("sweep " + sh(file.string()) + " --out '' --quiet --no-render", out, work), 2) << out;
  EXPECT_THAT(out, HasSubstr("--out \"\": must not be empty"));
  EXPECT_FALSE(fs::exists(work / "out"));
  fs::remove_all(work);
}

TEST(SmallOnes, ATimedOutCaseKeepsNoPartFile) {
  const fs::path work = freshDir("timeout");
  const fs::path file = work / "slow.yaml";
  writeFile(file, "name: slow\nbase: " + sourceDir() + kPaper3 +
                      "\nset: {simulation.duration: 1000, output.sample_hz: 1000, allocator.method: exact}\n"
                      "axes:\n  grid:\n    controller.kp: [500]\n");
  const fs::path dir = work / "out";
  std::string out;
  EXPECT_EQ(runCli("sweep " + sh(file.string()) + " --out " + sh(dir.string()) +
                       " --case-timeout 3 --quiet --no-render -j 1",
                   out),
            1)
      << out;
  const fs::path cdir = dir / sweep::kCasesDir / "0000";
  ASSERT_TRUE(fs::is_directory(cdir)) << out;
  EXPECT_THAT(readFile(cdir / sweep::kCaseFile), HasSubstr("timeout"));
  for (const auto& e : fs::recursive_directory_iterator(cdir))
    EXPECT_NE(e.path().extension(), ".part") << e.path();
  fs::remove_all(work);
}

}  // namespace
}  // namespace cddr
