// A sweep's cases (sweep_file.hpp): the grid, zipped and random axes
// expanded into one list of overrides per case, and every case's scenario
// loaded before anything runs.
#include "sweep_file.hpp"

#include "capped_read.hpp"

#include "scenario.hpp"
#include "scenario_text.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace cddr::sweep {
namespace {

/// Bad cases shown in full before "... and N more".
constexpr std::size_t kShownBadCases = 10;

/// Uniform in [0, 1) from 53 bits of the engine (exact, portable).
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace

std::string numberText(double v) {
  std::string t = scenario::text::formatNumber(v);
  if (t.size() > 2 && t.compare(t.size() - 2, 2, ".0") == 0 && t.find_first_of("eE") == std::string::npos)
    t.resize(t.size() - 2);
  return t;
}

std::string caseId(int index, int count) {
  int digits = 4;
  for (int n = count - 1; n >= 10000; n /= 10) ++digits;
  std::string s = std::to_string(index);
  return std::string(s.size() < std::size_t(digits) ? digits - s.size() : 0, '0') + s;
}

std::vector<Case> expand(const SweepFile& s) {
  std::vector<const Axis*> grid, zip, random;
  for (const Axis& a : s.axes)
    (a.kind == AxisKind::Grid ? grid : a.kind == AxisKind::Zip ? zip : random).push_back(&a);
  const int samples = random.empty() ? 1 : s.samples;
  const std::size_t zipN = zip.empty() ? 1 : zip.front()->values.size();

  // The random values, sample by sample, keys in file order.
  std::vector<std::vector<std::string>> draws(samples, std::vector<std::string>(random.size()));
  std::mt19937_64 g(s.seed);
  for (int k = 0; k < samples && !random.empty(); ++k)
    for (std::size_t j = 0; j < random.size(); ++j) {
      const Axis& a = *random[j];
      double v = 0;
      switch (a.distribution) {
        case Distribution::Uniform: v = a.a + (a.b - a.a) * uniform01(g); break;
        case Distribution::Relative: v = a.b * (1 + a.a / 100 * (2 * uniform01(g) - 1)); break;
        case Distribution::Normal: {  // Box-Muller: u1 in (0, 1] keeps the log finite
          const double u1 = 1 - uniform01(g), u2 = uniform01(g);
          v = a.a + a.b * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
          break;
        }
      }
      draws[k][j] = numberText(v);
    }

  std::size_t gridN = 1;
  for (const Axis* a : grid) gridN *= a->values.size();
  const int total = static_cast<int>(gridN * zipN * samples);
  std::vector<Case> cases;
  cases.reserve(total);
  for (std::size_t gi = 0; gi < gridN; ++gi)
    for (std::size_t zi = 0; zi < zipN; ++zi)
      for (int si = 0; si < samples; ++si) {
        Case c;
        c.index = static_cast<int>(cases.size());
        c.id = caseId(c.index, total);
        c.render = s.render.mode == RenderSelection::Mode::All;
        // Grid digits: the last axis fastest.
        std::vector<std::size_t> digit(grid.size());
        std::size_t rest = gi;
        for (std::size_t j = grid.size(); j-- > 0;) {
          digit[j] = rest % grid[j]->values.size();
          rest /= grid[j]->values.size();
        }
        std::size_t gj = 0, zj = 0, rj = 0;
        for (const Axis& a : s.axes) {
          if (a.kind == AxisKind::Grid) c.values.push_back(a.values[digit[gj++]]);
          else if (a.kind == AxisKind::Zip) c.values.push_back(a.values[zi]), ++zj;
          else c.values.push_back(draws[si][rj++]);
        }
        c.overrides = s.set;
        for (std::size_t j = 0; j < s.axes.size(); ++j) c.overrides.push_back(s.axes[j].key + "=" + c.values[j]);
        cases.push_back(std::move(c));
      }
  return cases;
}

std::vector<std::string> validateCases(const SweepFile& s, const std::vector<Case>& cases) {
  std::string text;
  try {
    text = scenario::readCapped(s.base, "base scenario", scenario::scenarioFileCap(), "CDDR_MAX_SCENARIO_BYTES");
  } catch (const std::runtime_error& e) {
    throw SweepError(s.source_file + ": base: cannot read the base scenario `" + s.base + "`: " + e.what());
  }
  std::vector<std::string> bad, files{s.source_file, s.base};
  std::size_t rejected = 0;
  for (const Case& c : cases) {
    try {
      const scenario::Model m = scenario::parse(text, s.base, c.overrides);
      const std::string& f = m.scenario.trajectory.source_file;
      if (!f.empty()) {
        const std::string abs = std::filesystem::absolute(f).lexically_normal().string();
        if (std::find(files.begin(), files.end(), abs) == files.end()) files.push_back(abs);
      }
    } catch (const std::exception& e) {
      if (++rejected > kShownBadCases) continue;
      std::string swept;
      for (std::size_t j = 0; j < s.axes.size(); ++j) swept += (j ? ", " : "") + s.axes[j].key + "=" + c.values[j];
      std::string why = e.what();
      for (std::size_t p = 0; (p = why.find('\n', p)) != std::string::npos; p += 3) why.replace(p, 1, "\n    ");
      bad.push_back("case " + std::to_string(c.index) + " (" + swept + "): " + why);
    }
  }
  if (bad.empty()) return files;
  std::string m = s.source_file + ": " + std::to_string(rejected) + " of " + std::to_string(cases.size()) +
                  " cases are rejected, so nothing was run:";
  for (const std::string& b : bad) m += "\n  " + b;
  if (rejected > bad.size()) m += "\n  ... and " + std::to_string(rejected - bad.size()) + " more cases";
  throw SweepError(m);
}


}  // namespace cddr::sweep
