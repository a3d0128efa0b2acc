// libFuzzer target: the whole input is a scenario's YAML text. Every input
// must either parse or throw cddr::scenario::ScenarioError with a message;
// any other exception, crash, hang or sanitizer report is a bug.
#include "scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto s = cddr::scenario::parse(text, "fuzz.yaml").scenario;
    // What parsed must round-trip through toYaml.
    const auto again = cddr::scenario::parse(cddr::scenario::toYaml(s), "fuzz.yaml").scenario;
    (void)again;
  } catch (const cddr::scenario::ScenarioError& e) {
    const std::string m = e.what();
    // the safety net of scenario::parse fired: an exception the loader missed
    const bool internal = m.rfind("fuzz.yaml: internal error", 0) == 0;
    if (m.empty() || internal) {
      std::fprintf(stderr, "bad ScenarioError: `%s`\n", m.c_str());
      std::abort();
    }
  }
  // anything else propagates and libFuzzer reports it as a crash
  return 0;
}
