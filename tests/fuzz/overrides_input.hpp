// How a fuzz_overrides input becomes a scenario::parse call: shared by the
// fuzz target and the corpus replay in tests/test_scenario_robustness.cpp.
//
// The input is split at newlines. The first byte of the first line picks one
// of a few base scenario texts; every further line is one `--set` override.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cddr::fuzz {

struct OverridesInput {
  std::string base;                    ///< the scenario text
  std::vector<std::string> overrides;  ///< the --set strings
};

inline OverridesInput splitOverridesInput(const std::string& in) {
  static const char* const kBases[] = {
      "",
      "robot: {cables: 4, side: 1.0}\n",
      "robot:\n  anchors: [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]\n",
      "trajectory: {type: hold, center: [0.1, 0.0]}\nsimulation: {model: reduced}\n",
      "robot: 3\n",
  };
  constexpr std::size_t kCount = sizeof kBases / sizeof kBases[0];
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= in.size()) {
    const std::size_t nl = in.find('\n', start);
    lines.push_back(in.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  OverridesInput out;
  const std::size_t pick = lines[0].empty() ? 0 : static_cast<unsigned char>(lines[0][0]) % kCount;
  out.base = kBases[pick];
  out.overrides.assign(lines.begin() + 1, lines.end());
  return out;
}

}  // namespace cddr::fuzz
