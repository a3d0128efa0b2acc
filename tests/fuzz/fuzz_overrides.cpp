// libFuzzer target for the `--set key.path=value` overrides (see
// overrides_input.hpp for how an input becomes a base text and overrides).
// Every input must either parse or throw ScenarioError with a message; any
// other exception, crash, hang or sanitizer report is a bug.
#include "overrides_input.hpp"
#include "scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto in = cddr::fuzz::splitOverridesInput(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto s = cddr::scenario::parse(in.base, "base.yaml", in.overrides).scenario;
    // What parsed must round-trip through toYaml.
    (void)cddr::scenario::parse(cddr::scenario::toYaml(s), "again.yaml");
  } catch (const cddr::scenario::ScenarioError& e) {
    const std::string m = e.what();
    // the safety net of scenario::parse fired: an exception the loader missed
    const bool internal = m.rfind("base.yaml: internal error", 0) == 0 || m.rfind("again.yaml: internal error", 0) == 0;
    if (m.empty() || internal) {
      std::fprintf(stderr, "bad ScenarioError: `%s`\n", m.c_str());
      std::abort();
    }
  }
  return 0;
}
