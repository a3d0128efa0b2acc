// The program as a sweep script runs it, a new process each time:
//
//   BM_Cli_Startup        `cddr --help`: loading the program and its shared
//                         libraries, nothing else (the rendering module is
//                         not loaded; see scenarios/runner/render_module.hpp).
//   BM_Cli_RunNoRender    `cddr run <paper 3-cable case> --no-render --quiet`
//                         with the exact allocator at 1 kHz on the Simbody
//                         plant: start-up + simulation + outputs.
//
// The program is CDDR_BINARY (else the one built next to this benchmark).
#include <benchmark/benchmark.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace {

std::string cliSourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : CDDR_SOURCE_DIR_DEFAULT;
}

std::string cliBinary() {
  const char* exe = std::getenv("CDDR_BINARY");
  return exe ? exe : CDDR_BINARY_DEFAULT;
}

void runOrSkip(benchmark::State& state, const std::string& command) {
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) state.SkipWithError(("failed: " + command).c_str());
}

void BM_Cli_Startup(benchmark::State& state) {
  const std::string command = cliBinary() + " --help";
  for (auto _ : state) runOrSkip(state, command);
}
BENCHMARK(BM_Cli_Startup)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Cli_RunNoRender(benchmark::State& state) {
  const std::string command = cliBinary() + " run " + cliSourceDir() +
                              "/scenarios/paper/three_cable_feedforward.yaml --no-render --quiet"
                              " --set allocator.method=exact --set controller.rate_hz=1000 --out /tmp/cddr_bench_cli";
  for (auto _ : state) runOrSkip(state, command);
}
BENCHMARK(BM_Cli_RunNoRender)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
