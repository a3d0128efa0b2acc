// The rigid-cable stress sweeps of scenarios/sweeps/ (stress_rigid.yaml,
// stress_beyond.yaml) through the program build/cddr, at a size that fits
// CI: the shipped files with their random samples cut down to a few (every
// grid case kept: both rigid-cable methods, vertical and horizontal, every
// cable count, control rate and profile). Every case must complete, and no
// output sample may show a cable pulling with a negative tension (README,
// "The slack model": min_tension_N >= -1e-9 N). And every shipped scenario
// runs to its end on the second method, `simulation.integrator:
// time_stepping`, as test_shipped.cpp runs them on the first.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// The promised floor on every reported tension, N (README, "The slack
/// model"): the event witnesses hold a taut cable's multiplier above
/// -5e-10 N, and the time stepper's tensions are impulses >= 0 over a step.
constexpr double kTensionFloor_N = -1e-9;

fs::path sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? fs::path(dir) : fs::path(CDDR_SOURCE_DIR_AT_BUILD);
}

int runCommand(const std::string& cmd, std::string& output) {
  output.clear();
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One line of CSV into cells; a quoted cell (the grid's vector values, such
/// as "[0, -9.81]") is one cell.
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) cells.emplace_back();
    else cells.back() += c;
  }
  return cells;
}

std::vector<std::map<std::string, std::string>> readCsv(const fs::path& p) {
  std::istringstream in(readFile(p));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = splitCsv(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = splitCsv(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

/// A figure of summary.json, by a plain text search (the file is flat).
double summaryNumber(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\"\\s*:\\s*([-+0-9.eE]+)");
  std::smatch m;
  return std::regex_search(json, m, re) ? std::stod(m[1]) : std::nan("");
}

/// Runs scenarios/sweeps/<name>.yaml with `samples` random samples per grid
/// case; checks every case. Returns the rows of sweep.csv.
std::vector<std::map<std::string, std::string>> runStressSweep(const std::string& name, int samples) {
  const fs::path src = sourceDir();
  const fs::path dir = fs::temp_directory_path() / ("cddr_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = readFile(src / "scenarios" / "sweeps" / (name + ".yaml"));
  EXPECT_TRUE(std::regex_search(text, std::regex("samples: [0-9]+"))) << "premise: " << name << " has random samples";
  text = std::regex_replace(text, std::regex("samples: [0-9]+"), "samples: " + std::to_string(samples));
  text = std::regex_replace(text, std::regex("base: \\.\\./"), "base: " + (src / "scenarios").string() + "/");
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << text;
  std::string out;
  const int rc = runCommand(std::string(CDDR_BINARY) + " sweep " + file.string() + " --out " + (dir / "out").string() +
                                " --jobs 2 --no-render --quiet --case-timeout 300",
                            out);
  EXPECT_EQ(rc, 0) << "cddr sweep " << name << " (0 = every case completed):\n" << out;
  const auto rows = readCsv(dir / "out" / "sweep.csv");
  std::set<std::string> methods;
  int failed = 0;
  double lowest = 1e300;
  for (const auto& row : rows) {
    methods.insert(row.at("simulation.integrator"));
    if (row.at("status") != "completed") {
      ++failed;
      ADD_FAILURE() << name << " case " << row.at("index") << " (" << row.at("id") << "): " << row.at("status") << ", "
                    << row.at("failure_kind");
      continue;
    }
    const double T = std::stod(row.at("min_tension_N"));
    lowest = std::min(lowest, T);
    EXPECT_GE(T, kTensionFloor_N) << name << " case " << row.at("index") << " (" << row.at("id")
                                  << "): min_tension_N (expected >= " << kTensionFloor_N << " N)";
  }
  std::printf("[ metrics  ] %s: %zu cases, %d failed, lowest min_tension_N %.3g N\n", name.c_str(), rows.size(), failed,
              lowest);
  EXPECT_EQ(methods, (std::set<std::string>{"auto", "time_stepping"})) << "premise: both rigid-cable methods ran";
  fs::remove_all(dir);
  return rows;
}

TEST(StressSweep, EveryRandomSlackHeavyRobotCompletesOnBothMethodsWithoutANegativeTension) {
  // 2 methods x vertical/horizontal x 3, 4, 6 cables x continuous, 1 kHz,
  // 250 Hz x bang-bang/smooth = 72 grid cases, one random robot each.
  const auto rows = runStressSweep("stress_rigid", 1);
  EXPECT_EQ(rows.size(), 72u);
  int slackening = 0;
  for (const auto& row : rows)
    if (row.count("slack_events") && !row.at("slack_events").empty() && std::stod(row.at("slack_events")) > 0)
      ++slackening;
  EXPECT_GT(slackening, static_cast<int>(rows.size()) / 2) << "premise: most cases slacken their cables";
}

TEST(StressSweep, BeyondTheRangesEightCablesElasticCablesTorqueLimitsAndEncodersComplete) {
  const auto rows = runStressSweep("stress_beyond", 1);
  EXPECT_EQ(rows.size(), 32u);
}

TEST(StressSweep, PickAndPlaceWithTheStaticAllocationRunsToItsEndOnBothMethods) {
  // paths/pick_and_place.yaml with `allocation: static`: a cable slack for
  // 1.2 s while the end effector closes on its anchor, which stopped the
  // event-driven plant at t = 3.144 s ("unable to advance time"). Both
  // methods must run its 4 s with no negative tension.
  const fs::path src = sourceDir();
  const fs::path dir = fs::temp_directory_path() / ("cddr_test_pick_static_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const char* method : {"auto", "time_stepping"}) {
    std::string out;
    const int rc = runCommand(std::string(CDDR_BINARY) + " run " + (src / "scenarios/paths/pick_and_place.yaml").string() +
                                  " --set controller.allocation=static --set simulation.integrator=" + method +
                                  " --no-render --quiet --out " + (dir / method).string(),
                              out);
    EXPECT_EQ(rc, 0) << method << ":\n" << out;
    const std::string summary = readFile(dir / method / "summary.json");
    EXPECT_GE(summaryNumber(summary, "min_tension_N"), kTensionFloor_N) << method;
    EXPECT_GT(summaryNumber(summary, "slack_time_s"), 1.0) << method << ": premise: a cable is slack for over 1 s";
  }
  fs::remove_all(dir);
}

TEST(StressSweep, EveryShippedScenarioRunsToItsEndOnTheTimeSteppingMethod) {
  // The second method for rigid cables on every shipped scenario (a
  // reduced-plant scenario ignores the integrator; an elastic one steps its
  // springs with semi-implicit Euler): each completes, with no negative
  // tension on rigid cables.
  const fs::path src = sourceDir();
  const fs::path dir = fs::temp_directory_path() / ("cddr_test_shipped_ts_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  int runs = 0;
  for (const char* folder : {"paper", "paths", "beyond", "platform"})
    for (const auto& entry : fs::directory_iterator(src / "scenarios" / folder)) {
      if (entry.path().extension() != ".yaml") continue;
      const std::string name = std::string(folder) + "_" + entry.path().stem().string();
      std::string out;
      const int rc = runCommand(std::string(CDDR_BINARY) + " run " + entry.path().string() +
                                    " --set simulation.integrator=time_stepping --no-render --quiet --out " +
                                    (dir / name).string(),
                                out);
      ++runs;
      EXPECT_EQ(rc, 0) << entry.path() << " with time_stepping:\n" << out;
      const std::string summary = readFile(dir / name / "summary.json");
      const bool elastic = readFile(entry.path()).find("elastic") != std::string::npos;
      if (!elastic) {
        EXPECT_GE(summaryNumber(summary, "min_tension_N"), kTensionFloor_N) << entry.path() << " with time_stepping";
      }
    }
  EXPECT_GT(runs, 20) << "premise: the shipped scenarios were found under " << src / "scenarios";
  fs::remove_all(dir);
}

}  // namespace
