// Every scenario shipped in scenarios/ runs end to end through build/cddr,
// rendering included (at a small video size), and exits 0: the table tools
// pass --no-render and the render tests write their own CSV, so only this
// catches a shipped scenario whose outputs the renderer cannot read.
#include "run_files.hpp"

#include <cddr/render/timeseries.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::vector<std::string> shippedScenarios() {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(CDDR_SOURCE_DIR_AT_BUILD) / "scenarios"))
    if (e.is_regular_file() && e.path().extension() == ".yaml" &&
        e.path().parent_path().filename() != "sweeps")  // sweep files (test_sweep_file loads them)
      files.push_back(fs::relative(e.path(), fs::path(CDDR_SOURCE_DIR_AT_BUILD) / "scenarios").string());
  std::sort(files.begin(), files.end());
  return files;
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, RunsAndRendersEndToEnd) {
  const fs::path file = fs::path(CDDR_SOURCE_DIR_AT_BUILD) / "scenarios" / GetParam();
  std::string stem = GetParam();
  std::replace(stem.begin(), stem.end(), '/', '_');
  const fs::path dir = fs::temp_directory_path() / ("cddr_shipped_" + stem + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // Under tools/sanitize.sh the program runs with ASan, but without its leak
  // check: LeakSanitizer's tracer crashes now and then (signal 11, "Tracer
  // caught signal") while Mesa's llvmpipe threads are alive at exit, failing
  // a run that completed. The render tests check leaks in-process.
  const std::string cmd = "ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\" " + std::string(CDDR_BINARY) + " run " +
                          file.string() + " --out " + dir.string() +
                          " --quiet --set output.video.width=160 --set output.video.height=120 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  for (const std::string& f : {cddr::runfiles::kTimeSeries, cddr::runfiles::kSummary, cddr::runfiles::kScenario,
                               cddr::runfiles::kVideo, cddr::runfiles::kReport})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f << " missing\n" << out;
  EXPECT_TRUE(fs::is_directory(dir / cddr::runfiles::kPlots)) << out;
  // The run-output contract both ways on this run: every column read back
  // by its contract name, and summary.json read and written to the same text.
  const auto ts = cddr::render::TimeSeries::load((dir / cddr::runfiles::kTimeSeries).string());
  EXPECT_EQ(ts.columnNames(), cddr::runfiles::header(ts.numCables(), ts.torqueReading(), ts.platform()));
  std::ifstream in(dir / cddr::runfiles::kSummary, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(cddr::runfiles::summaryJson(cddr::runfiles::parseSummary(text.str(), "summary.json")), text.str());
  fs::remove_all(dir);
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param.substr(0, info.param.size() - 5);  // no ".yaml"
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ShippedScenario, ::testing::ValuesIn(shippedScenarios()), testName);

}  // namespace
