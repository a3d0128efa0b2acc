// Shared by the test_runner sources.
//
// The runner (scenarios/runner/run.hpp) and the program build/cddr: the
// summary's figures from a known time series, the files a run writes,
// determinism, and exit codes with messages for rejected input.
#pragma once

#include "commands.hpp"
#include "describe.hpp"
#include "path_files.hpp"
#include "run.hpp"
#include "scenario_schema.hpp"

#include <cddr/render/timeseries.hpp>
#include <cddr/robot.hpp>
#include <cddr/trajectory.hpp>

#include <gtest/gtest.h>

#include "choice_overrides.hpp"
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>


namespace cddr::runner_test {


namespace fs = std::filesystem;
using ::testing::HasSubstr;

inline std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

inline std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cddr_test_runner_" + name + "_" +
                                                    std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

/// Runs a shell command; returns its exit status, fills output with its
/// stdout and stderr together.
inline int runCommand(const std::string& command, std::string& output) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  output.clear();
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs build/cddr with arguments, as runCommand.
inline int runCli(const std::string& args, std::string& output) {
  return runCommand(std::string(CDDR_BINARY) + " " + args, output);
}

inline scenario::Model shortPaperScenario(double duration_s) {
  return scenario::load(
      sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
      {"allocator.method=exact", "simulation.duration=" + std::to_string(duration_s)});
}


/// summary.json without the wall-clock fields, which differ run to run.
inline std::string summaryWithoutWallTime(const fs::path& file) {
  auto j = nlohmann::json::parse(readFile(file));
  j.erase("wall_time_s");
  j.erase("realtime_factor");
  return j.dump();
}

}  // namespace cddr::runner_test
