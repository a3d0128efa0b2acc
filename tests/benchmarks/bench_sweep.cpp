// `cddr sweep` against the bare runs it stands for:
//
//   BM_Sweep_BareRuns/N     N separate `cddr run CASE --no-render --quiet`
//                           processes, one after the other: the cases alone.
//   BM_Sweep_Local/N/J      `cddr sweep` of the same N cases, --no-render,
//                           --jobs J: plan, validation of every case, the
//                           pool's worker processes, case folders, collect.
//
// The case is the paper's 3-cable case (Fig. 9) with the exact allocator at
// 1 kHz on the Simbody plant for 1 s, as BM_Cli_RunNoRender; the cases
// differ only by kp (2000 + i N/m), which does not change their cost.
// The sweep's overhead per case is Local/N/1 / BareRuns/N - 1 (goal < 5 %);
// the speed-up of two workers is Local/8/1 / Local/8/2 (2 cores: at most 2).
//
// The program is CDDR_BINARY (else the one built next to this benchmark).
#include <benchmark/benchmark.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::string sweepSourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : CDDR_SOURCE_DIR_DEFAULT;
}

std::string sweepBinary() {
  const char* exe = std::getenv("CDDR_BINARY");
  return exe ? exe : CDDR_BINARY_DEFAULT;
}

const std::string kWork = "/tmp/cddr_bench_sweep";
const std::string kCaseSets = " --set allocator.method=exact --set controller.rate_hz=1000";

/// A sweep file of `cases` cases, kp = 2000, 2001, ...
std::string writeSweep(int cases) {
  std::filesystem::create_directories(kWork);
  std::string kp;
  for (int i = 0; i < cases; ++i) kp += (i ? ", " : "") + std::to_string(2000 + i);
  const std::string file = kWork + "/sweep_" + std::to_string(cases) + ".yaml";
  std::ofstream(file) << "base: " << sweepSourceDir() << "/scenarios/paper/three_cable_feedforward.yaml\n"
                      << "set: {allocator.method: exact, controller.rate_hz: 1000}\n"
                      << "axes:\n  grid:\n    controller.kp: [" << kp << "]\n";
  return file;
}

bool runQuietly(benchmark::State& state, const std::string& command) {
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  state.SkipWithError(("failed: " + command).c_str());
  return false;
}

void BM_Sweep_BareRuns(benchmark::State& state) {
  const int cases = static_cast<int>(state.range(0));
  const std::string base = sweepBinary() + " run " + sweepSourceDir() +
                           "/scenarios/paper/three_cable_feedforward.yaml --no-render --quiet" + kCaseSets +
                           " --out " + kWork + "/bare --set controller.kp=";
  for (auto _ : state)
    for (int i = 0; i < cases; ++i)
      if (!runQuietly(state, base + std::to_string(2000 + i))) return;
  state.counters["cases"] = cases;
}
BENCHMARK(BM_Sweep_BareRuns)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Sweep_Local(benchmark::State& state) {
  const int cases = static_cast<int>(state.range(0)), jobs = static_cast<int>(state.range(1));
  const std::string command = sweepBinary() + " sweep " + writeSweep(cases) + " --out " + kWork + "/sweep" +
                              " --no-render --quiet --jobs " + std::to_string(jobs);
  for (auto _ : state)
    if (!runQuietly(state, command)) return;
  state.counters["cases"] = cases;
  state.counters["jobs"] = jobs;
}
BENCHMARK(BM_Sweep_Local)->Args({4, 1})->Args({8, 1})->Args({8, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
